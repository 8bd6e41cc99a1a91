#define _POSIX_C_SOURCE 200809L
#include "output_files.h"

#include "fail.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_OUTPUTS 64

struct pending_output {
    char *final_path;
    char *temp_path;
};

static struct pending_output pending[MAX_OUTPUTS];
static volatile sig_atomic_t pending_count;

static void discard_on_signal(int signal_number)
{
    for (int i = 0; i < pending_count; i++)
        if (pending[i].temp_path)
            unlink(pending[i].temp_path);
    signal(signal_number, SIG_DFL);
    raise(signal_number);
}

static void install_cleanup(void)
{
    static int installed;
    if (installed)
        return;
    installed = 1;
    atexit(output_files_discard);
    signal(SIGINT, discard_on_signal);
    signal(SIGTERM, discard_on_signal);
}

static char *directory_of(const char *path)
{
    char *dir = strdup(path);
    char *slash = dir ? strrchr(dir, '/') : NULL;
    if (!dir)
        tl_runtime_error("out of memory");
    if (!slash)
        strcpy(dir, ".");
    else if (slash == dir)
        dir[1] = '\0';
    else
        *slash = '\0';
    return dir;
}

void output_path_check(const char *option, const char *path)
{
    struct stat info;
    if (path[0] == '\0')
        tl_usage_error("%s needs a file name", option);
    if (stat(path, &info) == 0 && S_ISDIR(info.st_mode))
        tl_usage_error("%s %s is a directory: give a file name", option, path);
    char *dir = directory_of(path);
    if (stat(dir, &info) != 0 || !S_ISDIR(info.st_mode)) {
        free(dir);
        tl_usage_error("%s %s: directory does not exist; create it first", option, path);
    }
    int writable = access(dir, W_OK) == 0;
    free(dir);
    if (!writable)
        tl_usage_error("%s %s: directory is not writable; choose another path", option, path);
}

const char *output_file_begin(const char *final_path)
{
    if (pending_count == MAX_OUTPUTS)
        tl_runtime_error("too many output files in one run (at most %d)", MAX_OUTPUTS);
    install_cleanup();
    char *dir = directory_of(final_path);
    const char *base = strrchr(final_path, '/') ? strrchr(final_path, '/') + 1 : final_path;
    size_t size = strlen(dir) + strlen(base) + 32;
    char *temp = malloc(size);
    char *final_copy = strdup(final_path);
    if (!temp || !final_copy)
        tl_runtime_error("out of memory");
    snprintf(temp, size, "%s/.%s.%ld.tmp", dir, base, (long)getpid());
    free(dir);
    pending[pending_count].final_path = final_copy;
    pending[pending_count].temp_path = temp;
    pending_count++;
    return temp;
}

void output_files_commit(void)
{
    for (int i = 0; i < pending_count; i++) {
        if (rename(pending[i].temp_path, pending[i].final_path) != 0)
            tl_runtime_error("cannot rename %s to %s: %s", pending[i].temp_path,
                             pending[i].final_path, strerror(errno));
        free(pending[i].temp_path);
        free(pending[i].final_path);
        pending[i].temp_path = pending[i].final_path = NULL;
    }
    pending_count = 0;
}

void output_files_discard(void)
{
    for (int i = 0; i < pending_count; i++) {
        if (!pending[i].temp_path)
            continue; /* already committed */
        unlink(pending[i].temp_path);
        free(pending[i].temp_path);
        free(pending[i].final_path);
    }
    pending_count = 0;
}
