/* The one driver of every estimator (pbrt-v4's SampleT_maj shape): points come from the
 * collision process (tl_process.h) or from the estimator itself, the profile is evaluated at
 * each, and the estimator updates its state; its finish gives the sample's weight.
 *
 * A template: include it with TL_DRIVER_NAME set to an estimator's name to define
 * tl_NAME_run_chunk (the kernel includes it once, the host reference once per estimator).
 * Estimator NAME (estimators/NAME.h, registered in estimators/list.h) provides, on lanes:
 *   TL_NAME_POINTS     TL_POINTS_PROCESS (collisions of rate 1 / tl_NAME_step_scale), TL_POINTS_OWN
 *                      (tl_NAME_next), or TL_POINTS_EITHER (own for TL_SAMPLING_OWN)
 *   TL_NAME_DECISIONS(sampling)  TL_DECISIONS_NONE, TL_DECISIONS_EVERY_POINT (a decision
 *                      uniform beside each point's), or TL_DECISIONS_FIRST_BLOCK (only the
 *                      first four points of a sample read theirs: the driver draws decisions
 *                      only when some lane is at its first block, the other lanes' being unread)
 *   TL_NAME_SEGMENT_WALK  on majorant segments, the coordinate of its own points:
 *                      TL_WALK_MAJORANT (the majorant's depth; the only one for collisions)
 *                      or TL_WALK_SUPPORT (the length of the ray's support, tl_process.h)
 *   tl_NAME_params     per-configuration constants, from tl_NAME_prepare(params, config,
 *                      sampling)
 *   tl_NAME_state      per-lane state of a sample
 *   tl_NAME_step_scale(params)              process: 1 / its rate, 1 / mubar (the very
 *                      value the estimator divides by, so the two never disagree)
 *   tl_NAME_start(state, lanes, params)     a fresh sample on these lanes
 *   tl_NAME_next(state, lanes, u, decision, &x, params)
 *                      own points: the next point from uniform u; returns the lanes that
 *                      look it up (a lane that does not has finished its sample)
 *   tl_NAME_collide(state, at, x, mu, decision, params)
 *                      mu = mu(x) on the lanes in `at`; returns the lanes whose sample goes on
 *   tl_NAME_finish(state, lanes, params)    the weight of the samples ending on `lanes`
 * The host scales the weight by the estimator's factor (exp(-mu_c) for RRT) in double.
 * On a ray with majorant segments every estimator sees the homogeneous problem the ray maps
 * to (tl_process.h): collisions of constant rate Lambda, points and mu in its coordinate.
 *
 * Each lane runs one sample; a lane whose sample ends takes the next sample of the chunk at
 * once (lane l runs samples l, l + TL_LANES, ...). Every iteration draws four uniforms per
 * lane from the sample's point stream, block by block, so the host (one lane) and every lane
 * width draw the same numbers for the same sample and count the same lookups. */
#ifndef TL_DRIVER_NAME
#error "define TL_DRIVER_NAME before including tl_driver.h"
#endif

#define TL_E_(name, part) tl_##name##_##part
#define TL_E_X(name, part) TL_E_(name, part)
#define TL_E(part) TL_E_X(TL_DRIVER_NAME, part)
#define TL_E_MACRO_(name, part) TL_##name##_##part
#define TL_E_MACRO(name, part) TL_E_MACRO_(name, part)

#if TL_E_MACRO(TL_DRIVER_NAME, POINTS) == TL_POINTS_PROCESS
#define TL_E_HAS_PROCESS 1
#define TL_E_HAS_OWN 0
#elif TL_E_MACRO(TL_DRIVER_NAME, POINTS) == TL_POINTS_OWN
#define TL_E_HAS_PROCESS 0
#define TL_E_HAS_OWN 1
#else
#define TL_E_HAS_PROCESS 1
#define TL_E_HAS_OWN 1
#endif

/* Runs samples [chunk_begin, chunk_begin + chunk_size) of one configuration and writes the
 * chunk's sums. chunk_begin is a multiple of TL_CHUNK_SAMPLES, so its low word plus a
 * sample's offset never carries into the high word. */
TL_FUNC void TL_E(run_chunk)(TL_GLOBAL tl_chunk *out, const TL_GLOBAL tl_config *config,
                             const tl_profile *profile, TL_GLOBAL const tl_u32 *thresholds,
                             tl_u32 seed, tl_u32 stream, tl_u32 sampling, tl_u64 chunk_begin,
                             tl_u32 chunk_size)
{
    TL_E(params) params;
    TL_E(prepare)(&params, config, sampling);
    const tl_u32 low = (tl_u32)chunk_begin, high = (tl_u32)(chunk_begin >> 32);
    const int decides = TL_E_MACRO(TL_DRIVER_NAME, DECISIONS)(sampling);
    tl_vuint offset = TL_LANE_INDEX, block = 0u, points = 0u;
    tl_vmask active = TL_RMASK(TL_MASK(offset < chunk_size));
    tl_lane_totals totals;
    tl_lane_totals_clear(&totals);
    TL_E(state) state;
    TL_E(start)(&state, (tl_vmask)-1, &params); /* every lane, so none is left undefined */
    /* Estimators with their own points use the process only for its walk through the
     * segments (tl_segment_place). */
#if TL_E_HAS_PROCESS
    const int uses_process = !TL_E_HAS_OWN || sampling != TL_SAMPLING_OWN;
    tl_process process;
    tl_process_init(&process, sampling, TL_E(step_scale)(&params), profile,
                    TL_E_MACRO(TL_DRIVER_NAME, SEGMENT_WALK));
    if (uses_process)
        tl_process_start(&process, active, config, thresholds, low + offset, high, seed, stream);
#else
    const int uses_process = 0;
    tl_process process;
    tl_process_init(&process, sampling, (tl_real)1, profile,
                    TL_E_MACRO(TL_DRIVER_NAME, SEGMENT_WALK));
    (void)thresholds;
#endif
    tl_vmask going = active;
    while (TL_ANY(active)) {
        tl_vreal u[4], decision[4];
        tl_uniforms(u, config->index, low + offset, high, block, seed, stream | TL_PURPOSE_POINTS);
        if (tl_draws_decisions(decides, going, block))
            tl_uniforms(decision, config->index, low + offset, high, block, seed,
                        stream | TL_PURPOSE_DECISIONS);
        else
            for (int j = 0; j < 4; j++)
                decision[j] = (tl_real)0;
        block += 1u;
        for (int j = 0; j < 4; j++) {
            tl_vreal x;
#if TL_E_HAS_PROCESS && TL_E_HAS_OWN
            tl_vmask inside =
                going & (uses_process ? tl_process_next(&process, going, u[j], &x)
                                      : TL_E(next)(&state, going, u[j], decision[j], &x, &params));
#elif TL_E_HAS_PROCESS
            tl_vmask inside = going & tl_process_next(&process, going, u[j], &x);
#else
            tl_vmask inside = going & TL_E(next)(&state, going, u[j], decision[j], &x, &params);
#endif
#if TL_E_HAS_OWN
            if (!uses_process && profile->segment_count) /* own points are depths of the walk */
                x = tl_segment_place(&process, inside, x);
#endif
            tl_vreal mu = tl_profile_eval(profile, x);
            if (profile->segment_count)
                tl_segment_view(&process, &x, &mu);
            going = inside & TL_E(collide)(&state, inside, x, mu, decision[j], &params);
            points += TL_ONES(TL_IMASK(inside));
        }
        tl_vmask capped = going & TL_RMASK(TL_MASK(points > config->max_points));
        tl_vmask ended = active & ~(going & ~capped);
        if (!TL_ANY(ended))
            continue; /* most iterations on long paths */
        tl_vreal weight = TL_E(finish)(&state, ended, &params);
        tl_lane_totals_add(&totals, ended, weight, config->shift, points, capped);
        if (profile->segment_count) {
            tl_lane_totals_add_crossings(&totals, ended, process.crossings);
            process.crossings = TL_IMASK(ended) ? 0u : process.crossings;
        }

        /* Lanes whose sample ended take their next one, if the chunk has it. */
        tl_vimask ended_words = TL_IMASK(ended);
        offset = ended_words ? offset + (tl_u32)TL_LANES : offset;
        block = ended_words ? 0u : block;
        points = ended_words ? 0u : points;
        tl_vmask fresh = ended & TL_RMASK(TL_MASK(offset < chunk_size));
        active = (active & ~ended) | fresh;
        going = (going & ~ended) | fresh;
        TL_E(start)(&state, fresh, &params);
#if TL_E_HAS_PROCESS
        if (uses_process)
            tl_process_start(&process, fresh, config, thresholds, low + offset, high, seed, stream);
#endif
        if (!uses_process)
            tl_segment_restart(&process, fresh);
    }
    tl_lane_totals_write(&totals, out);
}

#undef TL_E_HAS_PROCESS
#undef TL_E_HAS_OWN
