/* Running the project's Python plotting module (python/tracklab). */
#define _POSIX_C_SOURCE 200809L
#include "cli/commands.h"

#include "core/fail.h"
#include "core/places.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef TRACKLAB_DEFAULT_PYTHON
#define TRACKLAB_DEFAULT_PYTHON ""
#endif
#ifndef TRACKLAB_SOURCE_PYTHON_DIR
#define TRACKLAB_SOURCE_PYTHON_DIR ""
#endif

extern char **environ;

static int is_executable(const char *path)
{
    return path && *path && access(path, X_OK) == 0;
}

static int is_directory(const char *path)
{
    struct stat info;
    return path && *path && stat(path, &info) == 0 && S_ISDIR(info.st_mode);
}

/* The package beside the binary when it runs from an install (PREFIX/share/tracklab/python),
 * else NULL. */
static const char *installed_module_dir(void)
{
    static char dir[PATH_MAX + 64];
    char program[PATH_MAX];
    if (program_directory(program, sizeof program) != 0)
        return NULL;
    snprintf(dir, sizeof dir, "%s/../share/tracklab/python", program);
    return is_directory(dir) ? dir : NULL;
}

/* Whether python runs and imports what the plotting package needs (scripts/requirements.txt:
 * numpy, matplotlib, pandas, pillow), its output discarded. */
static int has_plotting_modules(const char *python)
{
    char *argv[] = {(char *)python, "-c", "import numpy, matplotlib, pandas, PIL", NULL};
    posix_spawn_file_actions_t quiet;
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid;
    int ok = posix_spawn(&pid, python, &quiet, NULL, argv, environ) == 0;
    posix_spawn_file_actions_destroy(&quiet);
    int wstatus;
    while (ok && waitpid(pid, &wstatus, 0) < 0)
        ok = errno == EINTR;
    return ok && WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0;
}

/* The first python3 on PATH with the plotting package's requirements, or NULL. */
static const char *python_on_path(void)
{
    static char found[PATH_MAX];
    const char *path = getenv("PATH");
    for (const char *at = path; at && *at;) {
        size_t length = strcspn(at, ":");
        snprintf(found, sizeof found, "%.*s/python3", (int)length, length ? at : ".");
        if (is_executable(found) && has_plotting_modules(found))
            return found;
        at += length + (at[length] == ':');
    }
    return NULL;
}

/* TRACKLAB_PYTHON; else, from the build tree, the Python the build was configured with (the
 * project's .venv); else a python3 on PATH with the requirements. An installed program
 * never uses the build's: the source tree may be gone. */
const char *plotting_python(void)
{
    const char *configured = getenv("TRACKLAB_PYTHON");
    if (is_executable(configured))
        return configured;
    if (!installed_module_dir() && is_executable(TRACKLAB_DEFAULT_PYTHON))
        return TRACKLAB_DEFAULT_PYTHON;
    return python_on_path();
}

/* The package beside an installed binary, else the source tree's. */
const char *plotting_module_dir(void)
{
    const char *installed = installed_module_dir();
    if (installed)
        return installed;
    return is_directory(TRACKLAB_SOURCE_PYTHON_DIR) ? TRACKLAB_SOURCE_PYTHON_DIR : NULL;
}

int run_plotting_module(const char *module, const char *const *arguments)
{
    const char *python = plotting_python(), *dir = plotting_module_dir();
    if (!python || !dir)
        return -1;
    char *argv[64];
    int argc = 0;
    argv[argc++] = (char *)python;
    argv[argc++] = "-m";
    argv[argc++] = (char *)module;
    for (int i = 0; arguments[i] && argc < 63; i++)
        argv[argc++] = (char *)arguments[i];
    argv[argc] = NULL;
    const char *old = getenv("PYTHONPATH");
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s%s%s", dir, old && *old ? ":" : "", old ? old : "");
    setenv("PYTHONPATH", path, 1);
    pid_t pid;
    int status = posix_spawn(&pid, python, NULL, NULL, argv, environ);
    if (status != 0)
        tl_runtime_error("cannot run %s: %s", python, strerror(status));
    int wstatus;
    while (waitpid(pid, &wstatus, 0) < 0)
        if (errno != EINTR)
            tl_runtime_error("waiting for %s: %s", python, strerror(errno));
    if (WIFEXITED(wstatus))
        return WEXITSTATUS(wstatus);
    return 128 + (WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0);
}
