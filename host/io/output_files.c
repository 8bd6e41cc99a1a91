#define _XOPEN_SOURCE 700 /* realpath */
#include "io/output_files.h"

#include "core/fail.h"
#include "core/signals.h"
#include "core/text.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

#define MAX_OUTPUTS 64

enum target_kind {
    TARGET_FILE,      /* a regular file or a new name: temporary, then rename */
    TARGET_SPECIAL,   /* a device or FIFO by name: opened and written in place */
    TARGET_DESCRIPTOR /* "-", /dev/stdout, /dev/fd/N: the open descriptor, written as it is */
};

/* Which file a path is, whatever the spelling: an existing file by device and inode, a new
 * one by its directory's device and inode and its name. */
struct file_identity {
    int exists;
    dev_t device;
    ino_t inode;
    char *name; /* of a new file */
};

struct pending_output {
    char *option;
    char *path;   /* as given */
    char *target; /* symbolic links resolved */
    char *temp;
    enum target_kind kind;
    int descriptor;
    struct file_identity identity;
};

struct planned_input {
    char *option;
    char *path;
    struct file_identity identity;
};

static struct pending_output pending[MAX_OUTPUTS];
static volatile sig_atomic_t pending_count;
static struct planned_input *inputs; /* as many as a merge has parts */
static int input_count;

static const char *const extensions[FORMAT_COUNT] = {".csv", ".exr", ".png", ".json",
                                                     ".tlp", ".pdf", ".md"};

static void discard_on_signal(int signal_number)
{
    for (int i = 0; i < pending_count; i++)
        if (pending[i].temp)
            unlink(pending[i].temp);
    signal(signal_number, SIG_DFL);
    raise(signal_number);
}

static void install_cleanup(void)
{
    static int installed;
    /* Test hook (tests/interruption.sh): without the handlers, the test must see leftovers. */
    if (installed || getenv("TRACKLAB_TEST_NO_CLEANUP"))
        return;
    installed = 1;
    atexit(outputs_discard);
    static const int signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
    handle_signals(signals, (int)(sizeof signals / sizeof signals[0]), discard_on_signal);
}

static char *copy_text(const char *text)
{
    char *copy = strdup(text);
    if (!copy)
        tl_runtime_error("out of memory");
    return copy;
}

static char *directory_of(const char *path)
{
    char *dir = copy_text(path);
    char *slash = strrchr(dir, '/');
    if (!slash)
        strcpy(dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    return dir;
}

static const char *base_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

/* The descriptor a path names if it is one of this process's open descriptors, seen
 * through /proc/self/fd/N or /dev/fd/N (where /dev/stdout leads): reopening such a path
 * would truncate a ">>" file and cannot open a pipe's "pipe:[N]". Else -1. */
static int descriptor_named(const char *path)
{
    const char *base = base_of(path);
    if (!*base || strspn(base, "0123456789") != strlen(base) || strlen(base) > 9)
        return -1;
    char *dir = directory_of(path);
    char resolved[PATH_MAX], own[64], thread_own[96];
    int found = realpath(dir, resolved) != NULL;
    free(dir);
    snprintf(own, sizeof own, "/proc/%ld/fd", (long)getpid());
    snprintf(thread_own, sizeof thread_own, "/proc/%ld/task/%ld/fd", (long)getpid(),
             (long)getpid());
    if (!found || (strcmp(resolved, own) != 0 && strcmp(resolved, thread_own) != 0))
        return -1;
    return atoi(base);
}

/* A symbolic link's target (following chains), existing or not; stops at a path that names
 * an open descriptor (*descriptor >= 0 then, else -1). */
static char *follow_links(const char *option, const char *path, int *descriptor)
{
    char *current = copy_text(path);
    for (int hops = 0; hops < 40; hops++) {
        struct stat info;
        if ((*descriptor = descriptor_named(current)) >= 0)
            return current;
        if (lstat(current, &info) != 0 || !S_ISLNK(info.st_mode))
            return current;
        char link[PATH_MAX];
        ssize_t n = readlink(current, link, sizeof link - 1);
        if (n < 0)
            tl_usage_error("%s %s: cannot read the link: %s", option, text_quoted(path),
                           strerror(errno));
        link[n] = '\0';
        char *next;
        if (link[0] == '/') {
            next = copy_text(link);
        } else {
            char *dir = directory_of(current);
            next = malloc(strlen(dir) + strlen(link) + 2);
            if (!next)
                tl_runtime_error("out of memory");
            sprintf(next, "%s/%s", dir, link);
            free(dir);
        }
        free(current);
        current = next;
    }
    tl_usage_error("%s %s: too many levels of symbolic links", option, text_quoted(path));
}

/* A known format's extension on the wrong option ("--exr out.png") is a mistake. */
static void check_extension(const char *option, const char *path, enum output_format format)
{
    const char *dot = strrchr(base_of(path), '.');
    if (!dot)
        return;
    for (int f = 0; f < FORMAT_COUNT; f++)
        if (f != (int)format && strcasecmp(dot, extensions[f]) == 0)
            tl_usage_error("%s %s: the name ends in %s, but %s writes %s; fix the name or the "
                           "option",
                           option, text_quoted(path), extensions[f], option,
                           extensions[format] + 1);
}

/* Removes temporaries a killed run left for this base name: .BASE.tracklab-PID.tmp with no
 * live PID. */
static void remove_stale_temps(const char *dir, const char *base)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    char prefix[NAME_MAX + 1];
    snprintf(prefix, sizeof prefix, ".%.*s.tracklab-", NAME_MAX - 40, base);
    size_t prefix_length = strlen(prefix);
    struct dirent *entry;
    while ((entry = readdir(d))) {
        if (strncmp(entry->d_name, prefix, prefix_length) != 0)
            continue;
        char *end;
        long pid = strtol(entry->d_name + prefix_length, &end, 10);
        if (strcmp(end, ".tmp") != 0 || pid <= 0 || pid == (long)getpid())
            continue;
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue;
        char stale[PATH_MAX];
        snprintf(stale, sizeof stale, "%s/%s", dir, entry->d_name);
        unlink(stale);
    }
    closedir(d);
}

static char *temp_name(const char *target)
{
    char *dir = directory_of(target);
    const char *base = base_of(target);
    size_t size = strlen(dir) + NAME_MAX + 2;
    char *temp = malloc(size);
    if (!temp)
        tl_runtime_error("out of memory");
    /* ".", up to NAME_MAX - 40 bytes of the name, ".tracklab-", a pid, ".tmp" */
    snprintf(temp, size, "%s/.%.*s.tracklab-%ld.tmp", dir, NAME_MAX - 40, base, (long)getpid());
    remove_stale_temps(dir, base);
    free(dir);
    return temp;
}

static void check_directory(const char *option, const char *path, const char *target)
{
    char *dir = directory_of(target);
    struct stat info;
    if (stat(dir, &info) != 0 || !S_ISDIR(info.st_mode)) {
        free(dir);
        tl_usage_error("%s %s: directory does not exist; create it first", option,
                       text_quoted(path));
    }
    int writable = access(dir, W_OK) == 0;
    free(dir);
    if (!writable)
        tl_usage_error("%s %s: directory is not writable; choose another path", option,
                       text_quoted(path));
}

/* Fills id for the file at path (symbolic links and ".." resolved by the kernel). */
static void identify(const char *path, struct file_identity *id)
{
    struct stat info;
    *id = (struct file_identity){0};
    if (stat(path, &info) == 0) {
        id->exists = 1;
    } else {
        char *dir = directory_of(path);
        int found = stat(dir, &info) == 0;
        free(dir);
        if (!found)
            return; /* refused elsewhere: its directory does not exist */
        id->name = copy_text(base_of(path));
    }
    id->device = info.st_dev;
    id->inode = info.st_ino;
}

static int same_file(const struct file_identity *a, const struct file_identity *b)
{
    if (a->exists != b->exists || (!a->exists && (!a->name || !b->name)))
        return 0;
    return a->device == b->device && a->inode == b->inode &&
           (a->exists || strcmp(a->name, b->name) == 0);
}

/* A checkpoint may be the file it resumes; any other output on an input would destroy it. */
static int may_share(const struct pending_output *o, const struct planned_input *in)
{
    return strcmp(o->option, "--checkpoint") == 0 && strcmp(in->option, "--resume") == 0;
}

static void refuse_output_on_input(const struct pending_output *o, const struct planned_input *in)
{
    tl_usage_error("%s %s is the same file as the input %s %s: it would be overwritten; give "
                   "the output another path",
                   o->option, text_quoted(o->path), in->option, text_quoted(in->path));
}

static void check_collision(const struct pending_output *o)
{
    for (int i = 0; i < pending_count; i++)
        if (same_file(&o->identity, &pending[i].identity))
            tl_usage_error("%s %s writes to the same file as another output (%s); give each "
                           "output its own path",
                           o->option, text_quoted(o->path), text_quoted(pending[i].path));
    for (int i = 0; i < input_count; i++)
        if (same_file(&o->identity, &inputs[i].identity) && !may_share(o, &inputs[i]))
            refuse_output_on_input(o, &inputs[i]);
}

/* The identity of an open descriptor's file; usage errors if it cannot take an output. */
static void plan_descriptor(struct pending_output *o)
{
    int flags = fcntl(o->descriptor, F_GETFL);
    struct stat info;
    if (flags < 0 || fstat(o->descriptor, &info) != 0)
        tl_usage_error("%s %s: descriptor %d is not open; redirect it (%d>FILE) or give a file "
                       "name",
                       o->option, text_quoted(o->path), o->descriptor, o->descriptor);
    if ((flags & O_ACCMODE) == O_RDONLY)
        tl_usage_error("%s %s: descriptor %d is open for reading only; redirect it (%d>FILE) or "
                       "give a file name",
                       o->option, text_quoted(o->path), o->descriptor, o->descriptor);
    o->identity = (struct file_identity){1, info.st_dev, info.st_ino, NULL};
}

static void plan_named(struct pending_output *o, enum output_format format)
{
    const char *option = o->option, *path = o->path;
    size_t length = strlen(path);
    if (path[length - 1] == '/')
        tl_usage_error("%s %s names a directory; give a file name", option, text_quoted(path));
    check_extension(option, path, format);
    o->target = follow_links(option, path, &o->descriptor);
    if (o->descriptor >= 0) {
        o->kind = TARGET_DESCRIPTOR;
        plan_descriptor(o);
        return;
    }
    struct stat info;
    if (stat(o->target, &info) == 0) {
        if (S_ISDIR(info.st_mode))
            tl_usage_error("%s %s is a directory: give a file name", option, text_quoted(path));
        if (S_ISSOCK(info.st_mode))
            tl_usage_error("%s %s is a socket; give a file name", option, text_quoted(path));
        o->kind = S_ISREG(info.st_mode) ? TARGET_FILE : TARGET_SPECIAL;
    }
    if (strlen(base_of(o->target)) > NAME_MAX)
        tl_usage_error("%s %s: the file name is longer than %d bytes", option, text_quoted(path),
                       NAME_MAX);
    if (o->kind == TARGET_FILE)
        check_directory(option, path, o->target);
    identify(o->target, &o->identity);
}

void output_plan(const char *option, const char *path, enum output_format format)
{
    if (pending_count == MAX_OUTPUTS)
        tl_usage_error("too many output files in one run (at most %d)", MAX_OUTPUTS);
    if (path[0] == '\0')
        tl_usage_error("%s needs a file name", option);
    /* Output names go verbatim into the JSON summary and the closing line. */
    if (!text_is_clean_utf8(path))
        tl_usage_error("%s %s: the name is not UTF-8 text (or holds control characters); give "
                       "another name",
                       option, text_quoted(path));
    struct pending_output o = {
        .option = copy_text(option), .path = copy_text(path), .descriptor = -1};
    if (strcmp(path, "-") == 0) {
        if (format != FORMAT_CSV && format != FORMAT_JSON)
            tl_usage_error("%s -: only CSV and JSON go to standard output; give a file name",
                           option);
        o.kind = TARGET_DESCRIPTOR;
        o.descriptor = STDOUT_FILENO;
        o.target = copy_text("-");
        plan_descriptor(&o);
    } else {
        plan_named(&o, format);
    }
    check_collision(&o);
    install_cleanup();
    pending[pending_count] = o;
    pending_count++;
}

void output_plan_input(const char *option, const char *path)
{
    struct planned_input in = {NULL, NULL, {0}};
    identify(path, &in.identity);
    if (!in.identity.exists)
        return; /* its reader says why it cannot be read */
    for (int i = 0; i < input_count; i++)
        if (same_file(&inputs[i].identity, &in.identity))
            return; /* known (figure reads a profile once per plane) */
    in.option = copy_text(option);
    in.path = copy_text(path);
    for (int i = 0; i < pending_count; i++)
        if (same_file(&pending[i].identity, &in.identity) && !may_share(&pending[i], &in))
            refuse_output_on_input(&pending[i], &in);
    struct planned_input *grown = realloc(inputs, (size_t)(input_count + 1) * sizeof *inputs);
    if (!grown)
        tl_runtime_error("out of memory");
    inputs = grown;
    inputs[input_count++] = in;
}

void output_plan_checkpoint(const char *path, const char *resume)
{
    int descriptor;
    char *target = follow_links("--checkpoint", path, &descriptor);
    struct stat info;
    if (descriptor >= 0 || (stat(target, &info) == 0 && !S_ISREG(info.st_mode)))
        tl_usage_error("--checkpoint %s is %s, not a file: a checkpoint is replaced atomically; "
                       "give the name of a new file (FILE.tlp)",
                       text_quoted(path),
                       descriptor >= 0          ? "an open descriptor"
                       : S_ISDIR(info.st_mode)  ? "a directory"
                       : S_ISFIFO(info.st_mode) ? "a FIFO"
                       : S_ISSOCK(info.st_mode) ? "a socket"
                                                : "a device");
    struct file_identity id, resumed = {0};
    identify(target, &id);
    if (resume)
        identify(resume, &resumed);
    if (id.exists && !same_file(&id, &resumed))
        tl_usage_error("--checkpoint %s already exists: continue it with --resume %s, or remove "
                       "it (a run never overwrites another run's checkpoint)",
                       text_quoted(path), text_quoted(path));
    free(id.name);
    free(resumed.name);
    free(target);
    /* Planned like an output for its directory and collisions; written in place as the run
     * goes (output_replace_now), never at commit. */
    output_plan("--checkpoint", path, FORMAT_PARTIAL);
}

static struct pending_output *find(const char *path)
{
    for (int i = 0; i < pending_count; i++)
        if (strcmp(pending[i].path, path) == 0)
            return &pending[i];
    tl_runtime_error("internal error: output %s was not planned", path);
}

const char *output_temp(const char *path)
{
    struct pending_output *o = find(path);
    if (!o->temp) {
        /* Devices, FIFOs and descriptors get their content copied in at commit; until then
         * it waits in the temporary directory. */
        if (o->kind == TARGET_FILE) {
            o->temp = temp_name(o->target);
        } else {
            const char *tmp = getenv("TMPDIR");
            char name[PATH_MAX];
            snprintf(name, sizeof name, "%s/tracklab-out", tmp && *tmp ? tmp : "/tmp");
            o->temp = temp_name(name);
        }
    }
    return o->temp;
}

/* Copies the temporary into a device, FIFO or descriptor, in place: a descriptor as it is
 * open (at its offset, appending under ">>"), never reopened or truncated. */
static void copy_into(const struct pending_output *o)
{
    int out = o->kind == TARGET_DESCRIPTOR ? o->descriptor : open(o->target, O_WRONLY | O_TRUNC);
    if (out < 0 && errno == EINVAL)
        out = open(o->target, O_WRONLY); /* devices that cannot be truncated */
    if (out < 0)
        tl_runtime_error("cannot write %s: %s", text_quoted(o->path), strerror(errno));
    int in = open(o->temp, O_RDONLY);
    if (in < 0)
        tl_runtime_error("cannot read back %s: %s", o->temp, strerror(errno));
    char buffer[1 << 16];
    for (;;) {
        ssize_t n = read(in, buffer, sizeof buffer);
        if (n == 0)
            break;
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            tl_runtime_error("cannot read back %s: %s", o->temp, strerror(errno));
        for (ssize_t done = 0; done < n;) {
            ssize_t w = write(out, buffer + done, (size_t)(n - done));
            if (w < 0 && errno == EINTR)
                continue;
            if (w < 0)
                tl_runtime_error("cannot write %s: %s", text_quoted(o->path), strerror(errno));
            done += w;
        }
    }
    close(in);
    if (o->kind != TARGET_DESCRIPTOR && close(out) != 0)
        tl_runtime_error("cannot write %s: %s", text_quoted(o->path), strerror(errno));
}

static void forget_pending(void)
{
    for (int i = 0; i < pending_count; i++) {
        struct pending_output *o = &pending[i];
        free(o->option);
        free(o->path);
        free(o->target);
        free(o->temp);
        free(o->identity.name);
    }
    pending_count = 0;
}

const char *outputs_commit(void)
{
    static char written[4096];
    written[0] = '\0';
    for (int i = 0; i < pending_count; i++) {
        struct pending_output *o = &pending[i];
        if (!o->temp)
            continue; /* planned but not produced (nothing to write) */
        if (o->kind == TARGET_FILE) {
            if (rename(o->temp, o->target) != 0)
                tl_runtime_error("cannot put %s in place: %s", text_quoted(o->path),
                                 strerror(errno));
        } else {
            copy_into(o);
            unlink(o->temp);
        }
        snprintf(written + strlen(written), sizeof written - strlen(written), "%s%s",
                 written[0] ? ", " : "", strcmp(o->path, "-") == 0 ? "stdout" : o->path);
        free(o->temp);
        o->temp = NULL;
    }
    forget_pending();
    return written;
}

void outputs_discard(void)
{
    for (int i = 0; i < pending_count; i++)
        if (pending[i].temp)
            unlink(pending[i].temp);
    forget_pending();
}

int output_replace_now(const char *path, int (*write_content)(const char *temp, void *data),
                       void *data)
{
    int descriptor; /* none: output_plan_checkpoint refuses descriptors */
    char *target = follow_links("--checkpoint", path, &descriptor);
    char *temp = temp_name(target);
    int status = write_content(temp, data);
    if (status == 0) {
        int fd = open(temp, O_RDONLY);
        status = fd >= 0 && fsync(fd) == 0 ? 0 : -1;
        if (fd >= 0)
            close(fd);
    }
    int saved = errno;
    if (status == 0 && rename(temp, target) != 0) {
        status = -1;
        saved = errno;
    }
    if (status != 0)
        unlink(temp);
    free(temp);
    free(target);
    errno = saved;
    return status;
}

const char *output_named(const char *message)
{
    static char named[2048];
    snprintf(named, sizeof named, "%s", message);
    for (int i = 0; i < pending_count; i++) {
        const char *temp = pending[i].temp;
        char *at = temp ? strstr(named, temp) : NULL;
        if (!at)
            continue;
        char rest[sizeof named];
        snprintf(rest, sizeof rest, "%s", at + strlen(temp));
        snprintf(at, sizeof named - (size_t)(at - named), "%s%s", pending[i].path, rest);
    }
    return named;
}

void output_close_checked(FILE *file, const char *path)
{
    int failed = ferror(file) || fflush(file) != 0;
    int error = errno;
    if (fclose(file) != 0 && !failed) {
        failed = 1;
        error = errno;
    }
    if (failed) /* the output's name, also where path is its temporary */
        tl_runtime_error("cannot write %s: %s", text_quoted(output_named(path)),
                         strerror(error ? error : EIO));
}
