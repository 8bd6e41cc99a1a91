/* tracklab profile: a volume ray's exact extinction as a CSV profile (z,mu), to plot, to
 * inspect, or to render with --profile FILE.csv --transmittance none. The ray is the one
 * render --volume takes from the same options. */
#include "cli/commands.h"

#include "cli/arguments.h"
#include "cli/volume_request.h"
#include "core/fail.h"
#include "core/text.h"
#include "io/output_files.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int command_profile(int argc, char **argv)
{
    struct parsed_args args;
    if (parse_arguments_or_help(CMD_PROFILE, argc, argv, 0, &args))
        return TL_EXIT_OK;
    if (!volume_requested(&args))
        tl_usage_error("profile writes a ray of a volume: give --volume FILE[:GRID]|NAME");
    const char *path = args.value[OPT_OUT] ? args.value[OPT_OUT] : "-";
    output_plan("--out", path, FORMAT_CSV);
    struct profile profile;
    volume_request_profile(&args, &profile);
    if (profile.kind == TL_PROFILE_CUBIC)
        tl_usage_error("profile: trilinear mu along a camera's ray, or one along no index axis, "
                       "is held as a cubic table (cubic between voxel-centre planes), which no "
                       "z,mu CSV holds exactly; render it with --ray U,V, or give --filter "
                       "nearest");
    FILE *file = fopen(output_temp(path), "w");
    if (!file)
        tl_runtime_error("--out %s: cannot write it", text_quoted(path));
    fprintf(file, "# %s\n# optical depth %.17g, transmittance %.17g\nz,mu\n", profile.name,
            profile.depth, exp(-profile.depth));
    for (int i = 0; i < profile.knot_count; i++) {
        char z[32], mu[32];
        format_shortest(z, profile.knot_z[i]);
        format_shortest(mu, profile.knot_g[i] * profile.scale);
        fprintf(file, "%s,%s\n", z, mu);
    }
    output_close_checked(file, path);
    const char *written = outputs_commit();
    if (!args.value[OPT_QUIET] && strcmp(path, "-") != 0)
        fprintf(stderr, "tracklab: %d knots, optical depth %.6g; wrote %s\n", profile.knot_count,
                profile.depth, written);
    profile_free(&profile);
    return TL_EXIT_OK;
}
