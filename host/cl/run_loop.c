#include "cl/run_loop.h"

#include "cl/host_reference.h"
#include "cl/progress.h"
#include "core/fail.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

static const double TARGET_ROUND_SECONDS = 0.3;
/* Round buffers hold at most this many bytes of moments. */
static const size_t ROUND_BYTES = (size_t)256 << 20;

/* A contiguous range of one class's members. */
struct group {
    int use_double, first, count;
};

struct round_work {
    const struct run_setup *setup;
    const struct config_class *classes;
    struct group *groups;
    int group_count;
    int next; /* the next group to take */
    pthread_mutex_t lock;
    uint64_t sample_begin;
    int chunks;
    struct moments *round; /* setup index i, chunk k at [i * chunks + k] */
};

/* Groups of about equal expected work, several per device so that the devices balance:
 * a group ends where the running cost passes the next multiple of total / parts. A sample
 * costs about 10 lookups on top of its own (tracklab bench). */
static int make_groups(const struct run_setup *s, const struct config_class classes[2],
                       int runner_count, struct group *groups, int capacity)
{
    int n = 0;
    for (int d = 0; d < 2; d++) {
        const struct config_class *c = &classes[d];
        if (c->count == 0)
            continue;
        int parts = runner_count > 1 ? 4 * runner_count : 1;
        double total = 0.0, sum = 0.0;
        for (int m = 0; m < c->count; m++)
            total += s->configs[c->members[m]].expected_points + 10.0;
        int first = 0, made = 0;
        for (int m = 0; m < c->count && n < capacity; m++) {
            sum += s->configs[c->members[m]].expected_points + 10.0;
            if (sum >= total * (made + 1) / parts || m == c->count - 1) {
                groups[n++] = (struct group){d, first, m + 1 - first};
                first = m + 1;
                made++;
            }
        }
    }
    return n;
}

static void scatter(struct round_work *w, const struct group *g, const struct moments *out)
{
    const struct config_class *c = &w->classes[g->use_double];
    for (int m = 0; m < g->count; m++) {
        int setup_index = c->members[g->first + m];
        memcpy(&w->round[(size_t)setup_index * (size_t)w->chunks],
               &out[(size_t)m * (size_t)w->chunks], (size_t)w->chunks * sizeof *out);
    }
}

struct worker {
    struct round_work *work;
    struct device_runner *runner;
    struct moments *buffer;
    size_t buffer_size;
};

static void *work_on_groups(void *data)
{
    struct worker *me = data;
    struct round_work *w = me->work;
    for (;;) {
        pthread_mutex_lock(&w->lock);
        int g = w->next < w->group_count ? w->next++ : -1;
        pthread_mutex_unlock(&w->lock);
        if (g < 0)
            return NULL;
        const struct group *group = &w->groups[g];
        size_t need = (size_t)group->count * (size_t)w->chunks;
        if (need > me->buffer_size) {
            free(me->buffer);
            me->buffer = malloc(need * sizeof *me->buffer);
            me->buffer_size = need;
            if (!me->buffer)
                tl_runtime_error("out of memory for a round");
        }
        device_runner_run(me->runner, group->use_double, group->first, group->count,
                          w->sample_begin, w->chunks, me->buffer);
        scatter(w, group, me->buffer);
    }
}

static void run_round(struct round_work *w, struct device_runner *runners, int runner_count,
                      struct worker *workers)
{
    w->next = 0;
    if (runner_count == 1) {
        workers[0].work = w;
        workers[0].runner = &runners[0];
        work_on_groups(&workers[0]);
        return;
    }
    pthread_t threads[MAX_DEVICES];
    for (int r = 0; r < runner_count; r++) {
        workers[r].work = w;
        workers[r].runner = &runners[r];
        if (pthread_create(&threads[r], NULL, work_on_groups, &workers[r]) != 0)
            tl_runtime_error("cannot start a thread for device %d", r);
    }
    for (int r = 0; r < runner_count; r++)
        pthread_join(threads[r], NULL);
}

/* The chunks of the configurations that run nothing (empty rays: every value 1 exactly, no
 * lookup), as the kernel would have reported them. */
static void fill_empty(const struct run_setup *s, uint64_t sample_begin, int chunks,
                       struct moments *round)
{
    static const double zero_sums[4] = {0.0, 0.0, 0.0, 0.0};
    uint64_t end = s->run->sample_end;
    for (int i = 0; i < s->count; i++) {
        if (!s->configs[i].empty)
            continue;
        for (int k = 0; k < chunks; k++) {
            uint64_t begin = sample_begin + (uint64_t)k * TL_CHUNK_SAMPLES;
            uint64_t rest = end > begin ? end - begin : 0;
            tl_u32 size = rest < TL_CHUNK_SAMPLES ? (tl_u32)rest : TL_CHUNK_SAMPLES;
            tl_chunk_counts counts = {.count = size};
            moments_from_sums(&round[(size_t)i * (size_t)chunks + (size_t)k], &counts, zero_sums,
                              1.0, 1.0);
        }
    }
}

void run_totals_of_state(const struct run_state *state, struct run_totals *totals)
{
    totals->samples = totals->lookups = totals->nonfinite = totals->truncated = 0;
    totals->crossings = 0;
    for (int i = 0; i < state->count; i++) {
        struct moments m;
        run_state_result(state, i, &m);
        totals->samples += m.count + m.nonfinite + m.truncated;
        totals->lookups += m.lookups;
        totals->crossings += m.crossings;
        totals->nonfinite += m.nonfinite;
        totals->truncated += m.truncated;
    }
}

static void report_round(const struct run_totals *totals, const struct round_work *w,
                         const struct device_runner *runners, int runner_count, double seconds,
                         double busy_before[])
{
    uint64_t first = w->sample_begin, last = first + (uint64_t)w->chunks * TL_CHUNK_SAMPLES;
    fprintf(stderr, "tracklab: round %d: samples %llu to %llu of %d configurations in %.3f s",
            totals->rounds, (unsigned long long)first, (unsigned long long)last, w->setup->count,
            seconds);
    for (int r = 0; r < runner_count; r++) {
        fprintf(stderr, "%s device [%d] busy %.3f s", r ? "," : ";", runners[r].target.index,
                runners[r].busy_seconds - busy_before[r]);
        busy_before[r] = runners[r].busy_seconds;
    }
    fprintf(stderr, "\n");
}

static int next_round_chunks(int chunks, double seconds, int limit)
{
    double scaled = seconds > 0.0 ? chunks * TARGET_ROUND_SECONDS / seconds : 4.0 * chunks;
    if (scaled > 4.0 * chunks)
        scaled = 4.0 * chunks;
    int next = scaled < 1.0 ? 1 : (int)scaled;
    return next > limit ? limit : next;
}

int run_loop(struct run_state *state, const struct run_setup *setup, struct device_runner *runners,
             int runner_count, const struct run_loop_options *o, struct run_totals *totals)
{
    memset(totals, 0, sizeof *totals);
    struct round_work work = {.setup = setup, .classes = runners[0].classes};
    struct group groups[4 * MAX_DEVICES * 2 + 2];
    work.groups = groups;
    work.group_count = make_groups(setup, work.classes, runner_count, groups,
                                   (int)(sizeof groups / sizeof *groups));
    pthread_mutex_init(&work.lock, NULL);
    struct worker workers[MAX_DEVICES];
    memset(workers, 0, sizeof workers);

    size_t per_chunk = (size_t)setup->count * sizeof(struct moments);
    int limit = (int)(ROUND_BYTES / (per_chunk ? per_chunk : 1));
    if (limit < 1)
        limit = 1;
    int chunks = o->fixed_chunks > 0 ? o->fixed_chunks : 1;
    work.round = malloc((size_t)(o->fixed_chunks > limit ? o->fixed_chunks : limit) * per_chunk);
    if (!work.round)
        tl_runtime_error("out of memory for a round of %d configurations", setup->count);

    struct progress progress;
    progress_start(&progress, o->label ? o->label : "tracklab", o->quiet);
    uint64_t total_chunks = run_state_chunks_left(state), done_chunks = 0;
    double start = monotonic_seconds();
    double busy_before[MAX_DEVICES];
    for (int r = 0; r < runner_count; r++)
        busy_before[r] = runners[r].busy_seconds;
    int finished = 1;
    while (run_state_chunks_left(state) > 0) {
        uint64_t left = run_state_chunks_left(state);
        work.chunks = (uint64_t)chunks < left ? chunks : (int)left;
        work.sample_begin = state->next_sample;
        double round_start = monotonic_seconds();
        run_round(&work, runners, runner_count, workers);
        fill_empty(setup, work.sample_begin, work.chunks, work.round);
        run_state_push(state, work.round, work.chunks);
        totals->rounds++;
        done_chunks += (uint64_t)work.chunks;
        double round_seconds = monotonic_seconds() - round_start;
        if (o->verbose)
            report_round(totals, &work, runners, runner_count, round_seconds, busy_before);
        if (o->fixed_chunks == 0)
            chunks = next_round_chunks(work.chunks, round_seconds, limit);
        progress_update(&progress, (double)done_chunks / (double)total_chunks,
                        (double)(state->next_sample - state->sample_begin) * setup->count);
        if (o->after_round && o->after_round(o->data, state)) {
            finished = run_state_chunks_left(state) == 0;
            break;
        }
    }
    progress_finish(&progress);
    totals->seconds = monotonic_seconds() - start;
    run_totals_of_state(state, totals);
    for (int r = 0; r < runner_count; r++)
        free(workers[r].buffer);
    free(work.round);
    pthread_mutex_destroy(&work.lock);
    return finished;
}

void run_loop_host(struct run_state *state, const struct run_setup *setup,
                   const struct config_class classes[2], struct run_totals *totals)
{
    memset(totals, 0, sizeof *totals);
    int chunks = (int)run_state_chunks_left(state);
    struct moments *round = malloc((size_t)setup->count * (size_t)chunks * sizeof *round);
    struct moments *out = malloc((size_t)setup->count * (size_t)chunks * sizeof *out);
    if (!round || !out)
        tl_runtime_error("out of memory for the host reference");
    double start = monotonic_seconds();
    for (int d = 0; d < 2; d++) {
        const struct config_class *c = &classes[d];
        if (c->count == 0)
            continue;
        host_reference_run(setup, c, 0, c->count, state->next_sample, chunks, out);
        for (int m = 0; m < c->count; m++)
            memcpy(&round[(size_t)c->members[m] * (size_t)chunks], &out[(size_t)m * (size_t)chunks],
                   (size_t)chunks * sizeof *out);
    }
    totals->seconds = monotonic_seconds() - start;
    fill_empty(setup, state->next_sample, chunks, round);
    run_state_push(state, round, chunks);
    run_totals_of_state(state, totals);
    totals->rounds = 1;
    free(round);
    free(out);
}
