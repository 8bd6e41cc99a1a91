#include "cli/cost_cache.h"

#include "io/output_files.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

enum { MAX_ENTRIES = 512, KEY_SIZE = 800, NAME_SIZE = 64 };
static const char UNMEASURED[] = "-"; /* a term not measured (an estimator off segments) */

struct entry {
    char device[KEY_SIZE], estimator[NAME_SIZE];
    struct cost_model model;
};

static struct entry entries[MAX_ENTRIES];
static int entry_count = -1; /* -1: not read yet */

static char path_text[4200], directory_text[4096];

const char *cost_cache_path(void)
{
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    /* The XDG rule: a relative XDG_CACHE_HOME is invalid and ignored. */
    if (xdg && xdg[0] == '/')
        snprintf(directory_text, sizeof directory_text, "%s/tracklab", xdg);
    else if (home && home[0])
        snprintf(directory_text, sizeof directory_text, "%s/.cache/tracklab", home);
    else
        return NULL;
    snprintf(path_text, sizeof path_text, "%s/cost-models.tsv", directory_text);
    return path_text;
}

const char *cost_cache_device_key(const struct cl_target *target)
{
    static char key[KEY_SIZE];
    snprintf(key, sizeof key, "%s | %s | %s", target->name, target->platform_name,
             target->driver_version);
    for (char *c = key; *c; c++)
        if (*c == '\t' || *c == '\n')
            *c = ' ';
    return key;
}

static void read_cache(void)
{
    if (entry_count >= 0)
        return;
    entry_count = 0;
    const char *path = cost_cache_path();
    FILE *f = path ? fopen(path, "r") : NULL;
    if (!f)
        return;
    char line[KEY_SIZE + 256];
    while (entry_count < MAX_ENTRIES && fgets(line, sizeof line, f)) {
        if (line[0] == '#')
            continue;
        struct entry *e = &entries[entry_count];
        char *device = strtok(line, "\t"), *estimator = strtok(NULL, "\t"),
             *per_sample = strtok(NULL, "\t\n"), *per_lookup = strtok(NULL, "\t\n"),
             *per_segment = strtok(NULL, "\t\n");
        if (!per_lookup || strlen(device) >= KEY_SIZE || strlen(estimator) >= NAME_SIZE)
            continue;
        char *end1, *end2, *end3 = "";
        e->model.per_sample = strtod(per_sample, &end1);
        e->model.per_lookup = strtod(per_lookup, &end2);
        /* A line of four fields (an older build's) or "-" has no per-segment term. */
        e->model.per_segment = NAN;
        if (per_segment && strcmp(per_segment, UNMEASURED) != 0)
            e->model.per_segment = strtod(per_segment, &end3);
        if (*end1 || *end2 || *end3 || !(e->model.per_sample >= 0.0) ||
            !(e->model.per_lookup > 0.0) || e->model.per_segment < 0.0)
            continue;
        strcpy(e->device, device);
        strcpy(e->estimator, estimator);
        entry_count++;
    }
    fclose(f);
}

int cost_cache_find(const char *device_key, const char *estimator, struct cost_model *out)
{
    read_cache();
    for (int i = 0; i < entry_count; i++)
        if (strcmp(entries[i].device, device_key) == 0 &&
            strcmp(entries[i].estimator, estimator) == 0) {
            *out = entries[i].model;
            return 1;
        }
    return 0;
}

static int write_entries(const char *temp, void *data)
{
    (void)data;
    FILE *f = fopen(temp, "w");
    if (!f)
        return -1;
    fputs("# tracklab cost models (advise --recalibrate renews them): device\testimator\t"
          "seconds per sample\tseconds per lookup\tseconds per segment step\n",
          f);
    for (int i = 0; i < entry_count; i++) {
        const struct cost_model *m = &entries[i].model;
        char segment[32];
        snprintf(segment, sizeof segment, "%.17g", m->per_segment);
        fprintf(f, "%s\t%s\t%.17g\t%.17g\t%s\n", entries[i].device, entries[i].estimator,
                m->per_sample, m->per_lookup, isnan(m->per_segment) ? UNMEASURED : segment);
    }
    return fclose(f) == 0 ? 0 : -1;
}

/* mkdir -p of the cache directory. */
static int make_directory(char *dir)
{
    for (char *c = dir + 1; *c; c++) {
        if (*c != '/')
            continue;
        *c = '\0';
        int failed = mkdir(dir, 0777) != 0 && errno != EEXIST;
        *c = '/';
        if (failed)
            return -1;
    }
    return mkdir(dir, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

int cost_cache_store(const char *device_key, const char *estimator, const struct cost_model *model)
{
    read_cache();
    int i = 0;
    while (i < entry_count && (strcmp(entries[i].device, device_key) != 0 ||
                               strcmp(entries[i].estimator, estimator) != 0))
        i++;
    if (i == MAX_ENTRIES || strlen(device_key) >= KEY_SIZE || strlen(estimator) >= NAME_SIZE)
        return -1;
    if (i == entry_count)
        entry_count++;
    snprintf(entries[i].device, KEY_SIZE, "%s", device_key);
    snprintf(entries[i].estimator, NAME_SIZE, "%s", estimator);
    entries[i].model = *model;
    const char *path = cost_cache_path();
    if (!path || make_directory(directory_text) != 0 ||
        output_replace_now(path, write_entries, NULL) != 0) {
        fprintf(stderr,
                "tracklab: warning: cannot keep the cost model in %s: %s; it will be "
                "measured again next time\n",
                path ? path : "a cache (set XDG_CACHE_HOME or HOME)", strerror(errno));
        return -1;
    }
    return 0;
}
