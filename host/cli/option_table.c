#include "cli/option_table.h"

#include "core/estimator.h"

#include <stdio.h>
#include <string.h>

static const struct command_spec commands[COMMAND_COUNT] = {
    [CMD_RENDER] = {"render", "--profile NAME|FILE.csv [options]",
                    "one plane of configurations into EXR, CSV, PNG, partial and JSON files",
                    "Runs an estimator for every configuration of a plane of its two parameters\n"
                    "(x left to right, y growing upwards) and writes the measured mean, variance\n"
                    "and cost of each with the closed forms where they exist."},
    [CMD_FIGURE] = {"figure", "--out DIR [options]",
                    "the supplement's figure set (and, with --estimators, the comparison)",
                    "Renders every built-in profile at T = 0.25 and T = 0.05 into DIR,\n"
                    "PROFILE_T25.exr, .csv, .mean.png, .log10_variance.png (with --estimators,\n"
                    "ESTIMATOR/PROFILE_T25...), then composes figures 1-3 (and 4, which\n"
                    "estimator at what cost) with the project's plotting module."},
    [CMD_BENCH] = {"bench", "[options]", "time the kernel against the scalar C build",
                   "Times the OpenCL kernel and the scalar C build of the same estimator code\n"
                   "(OpenMP over configurations) on one workload in one process, prints the\n"
                   "medians and their ratio, fits the cost per sample and per lookup, and checks\n"
                   "that both counted the same lookups and agree statistically. Default workload:\n"
                   "bump at T = 0.05, a 256x256 plane on the default axes, 1024 samples (one-row\n"
                   "planes: 256 configurations, 262144 samples)."},
    [CMD_MERGE] = {"merge", "PART.tlp... [outputs]",
                   "combine partial results (tiles, sample ranges) into one",
                   "Merges partial results of one run, split by tiles or by sample ranges, and\n"
                   "writes what render would have written for the whole. Parts that do not belong\n"
                   "together are refused; a gap in the sample ranges too, unless --allow-gaps."},
    [CMD_PLOT] = {"plot", "FILE.exr|FILE.csv|FILE.tlp --out FILE.png|.pdf",
                  "panels of any single render (mean, log10 variance, z-score, reliability)",
                  "Plots one render with the project's plotting module, reading the axes and\n"
                  "the overlay lines from the file's metadata."},
    [CMD_DEVICES] = {"devices", "", "list OpenCL platforms and devices",
                     "Lists OpenCL platforms and devices with their versions, fp64 support and\n"
                     "the kernel variant tracklab would choose, with why; the index in brackets\n"
                     "is what --device takes."},
    [CMD_ESTIMATORS] = {"estimators", "",
                        "list the estimators: parameters, axes, samplings, closed forms",
                        "One line per estimator: its name first, then its parameters, the plane's\n"
                        "axes, the samplings, whether it is unbiased and whether it has closed\n"
                        "forms; then its citation."},
    [CMD_COLUMNS] = {"columns", "", "list the output columns (CSV and EXR)",
                     "The columns of the CSV output, their EXR channels and meanings."},
    [CMD_ADVISE] = {"advise",
                    "--profile NAME|FILE.csv | --volume V [--view AXIS] [--ray U,V] [options]",
                    "the best parameters of every estimator for a medium, ranked by efficiency",
                    "For every estimator, searches its parameters for the largest predicted\n"
                    "efficiency 1 / (error x seconds per sample) from its closed forms (else a\n"
                    "short pilot run) and the device's cost model (calibrated once per device,\n"
                    "estimator and kind of medium, a profile on bump and a volume on a volume's\n"
                    "image, then cached); biased estimators count their bias at the budget. A\n"
                    "single value of a parameter option fixes that parameter. On a volume, the\n"
                    "estimators that run on majorant segments also get the grid resolution, the\n"
                    "control and the majorant scale searched, the cost model charging each step\n"
                    "of the walk through the segments.\n"
                    "--verify renders every recommendation at the budget and compares."},
    [CMD_VOLUMES] = {"volumes", "[FILE[:GRID]|NAME] | make NAME --out FILE.vdb",
                     "list a volume file's grids or the built-in volumes; write a built-in as .vdb",
                     "Lists each grid of an OpenVDB or NanoVDB file: its value type, active voxel\n"
                     "count, index bounding box of the active voxels, world bounding box of their\n"
                     "voxel cubes, and min and max of the active values. FILE:GRID loads that\n"
                     "grid with every check a run makes. With no file, the built-in volumes\n"
                     "(64^3 voxels over world [0, 1]^3), or one by NAME; 'make NAME' writes one\n"
                     "as an OpenVDB file (grid 'density', every voxel of its box active)."},
    [CMD_PROFILE] = {"profile",
                     "--volume FILE[:GRID]|NAME [--view AXIS] [--ray U,V] [--out FILE.csv]",
                     "write a volume ray's exact extinction as a CSV profile",
                     "Writes the knots z,mu of the ray that --volume, --view, --ray and\n"
                     "--density-scale choose, as render takes them: the exact piecewise-linear\n"
                     "extinction along the ray (a knot on every voxel-centre plane), on z from 0\n"
                     "to 1 across the grid's support, mu scaled by its world length so that the\n"
                     "optical depth is the ray's. 'render --profile FILE.csv --transmittance\n"
                     "none' then renders the same ray. With trilinear interpolation a ray\n"
                     "along no index axis of the grid (a camera's, a rotated or sheared grid's)\n"
                     "is cubic between the planes, which no z,mu table holds: refused (render\n"
                     "takes it, as an exact cubic table)."},
    [CMD_HELP] = {"help", "[COMMAND] [--man]", "help on a command; --man prints tracklab(1)",
                  "'tracklab help COMMAND' is 'tracklab COMMAND --help'."},
    [CMD_SWEEP] = {"sweep", "--volume V [--view AXIS] [--size WxH] [options]",
                   "image-level error and cost of estimators over majorant grids and controls",
                   "Renders the view's image (one ray per pixel) for every estimator, majorant\n"
                   "grid resolution and control of the lists, and writes a table of each one's\n"
                   "image error (the sum over rays of the variance, or of N times the MSE for\n"
                   "biased estimators), lookups per ray and kernel seconds, with their products,\n"
                   "the closed forms' where they exist, and each estimator's best."},
    [CMD_VERSION] = {"version", "", "print the version", "Prints the program's version."},
};

static const struct option_spec fixed_options[OPT_FIXED_COUNT] = {
    {OPT_HELP, "--help", 'h', NULL, "this help", 0xFFFFu, NULL},
    {OPT_QUIET, "--quiet", 'q', NULL, "only warnings and errors on stderr", 0xFFFFu, NULL},
    {OPT_VERBOSE, "--verbose", 'v', NULL,
     "also the kernels' variants and a line per round (its seconds, each device's busy time)",
     RUNS | ON(CMD_MERGE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_ESTIMATOR, "--estimator", 0, "NAME",
     "the estimator (default rrt); 'tracklab estimators' lists them",
     ON(CMD_RENDER) | ON(CMD_BENCH), NULL},
    {OPT_ESTIMATORS, "--estimators", 0, "all|LIST",
     "figure: also render these estimators' planes, then figure 4 and its table;\n"
     "advise: the estimators to advise on (default all)",
     ON(CMD_FIGURE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_PROFILE, "--profile", 0, "NAME|FILE.csv",
     "const, ramp_up, ramp_down, step, bump, spike, hole, cos, expfall, or a CSV\n"
     "with header 'z,mu' and knots from z=0 to 1 (piecewise linear)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_ADVISE), NULL},
    {OPT_TRANSMITTANCE, "--transmittance", 0, "T|none",
     "scale mu so that exp(-int mu) = T, 0 < T < 1 (default 0.25; bench 0.05);\n"
     "'none' keeps a CSV profile's values",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_ADVISE), NULL},
    {OPT_SIZE, "--size", 0, "WxH",
     "configurations per plane (default 256x256; one-parameter estimators Wx1 with W\n"
     "the axis' whole numbers or 256); --volume without --ray: the view's image, one\n"
     "ray per pixel (default render 64x64, sweep 32x32, advise 16x16)",
     RUNS | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_SAMPLES, "--samples", 0, "N",
     "samples per configuration, 2 to 2^48 (default 4096; figure 2048, bench 1024)",
     RUNS | ON(CMD_SWEEP), NULL},
    {OPT_SEED, "--seed", 0, "S", "random seed, 0 to 4294967295 (default 1)", RUNS | ON(CMD_ADVISE),
     NULL},
    {OPT_STREAM, "--stream", 0, "ESTIMATOR",
     "draw another estimator's random numbers (common random numbers; default its own)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_SWEEP), NULL},
    {OPT_SAMPLING, "--sampling", 0, "NAME",
     "how points are drawn: tracking, poisson, or the estimator's own ('tracklab\n"
     "estimators'; default the estimator's first)",
     RUNS, NULL},
    {OPT_PRECISION, "--precision", 0, "auto|float|double",
     "per-sample arithmetic: auto (default) runs float where the precision model\n"
     "allows it and double elsewhere; float or double refuse what they cannot do",
     RUNS, NULL},
    {OPT_MAX_LOOKUPS, "--max-lookups", 0, "N",
     "refuse runs expected to need more lookups (default 1e12, hours here)", RUNS, NULL},
    {OPT_DEVICE, "--device", 0, "SPEC",
     "index from 'tracklab devices', part of a device name, gpu or cpu (the first of\n"
     "that type, else exit 1), a comma-separated list, or 'all' (render); default the\n"
     "first GPU, else the first CPU device",
     RUNS | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_LANES, "--lanes", 0, "auto|1|4|8|16",
     "samples in flight per work-item (default auto: the device's native vector width)", RUNS,
     NULL},
    {OPT_LOCAL_SIZE, "--local-size", 0, "N", "work-group size (default from the device)", RUNS,
     NULL},
    {OPT_ACCUMULATE, "--accumulate", 0, "auto|double|float-float",
     "a chunk's sums for float samples (default auto: double with fp64, else\n"
     "float-float); double samples always sum in double",
     RUNS, NULL},
    {OPT_BATCH, "--batch", 0, "CHUNKS",
     "chunks of 1024 samples per round (default: adapt); results do not depend on it",
     ON(CMD_RENDER) | ON(CMD_FIGURE), NULL},
    {OPT_TILE, "--tile", 0, "X0:X1,Y0:Y1", "render only pixels [X0, X1) x [Y0, Y1) of the plane",
     ON(CMD_RENDER), NULL},
    {OPT_SAMPLE_RANGE, "--sample-range", 0, "A:B",
     "render samples [A, B) of every configuration (A a multiple of 1024; B too, or the\n"
     "run's --samples); write them with --partial and merge the parts",
     ON(CMD_RENDER), NULL},
    {OPT_SNAPSHOTS, "--snapshots", 0, "N,N,...|pow2",
     "also record the statistics at these sample counts (multiples of 1024; pow2:\n"
     "1024, 2048, 4096, ...): CSV rows and the partial file",
     ON(CMD_RENDER), NULL},
    {OPT_CHECKPOINT, "--checkpoint", 0, "FILE.tlp",
     "keep a partial result there, rewritten atomically every --checkpoint-every\n"
     "seconds and on SIGINT/SIGTERM/SIGHUP",
     ON(CMD_RENDER), NULL},
    {OPT_CHECKPOINT_EVERY, "--checkpoint-every", 0, "SECONDS",
     "seconds between checkpoints (default 60)", ON(CMD_RENDER), NULL},
    {OPT_RESUME, "--resume", 0, "FILE.tlp",
     "continue the run a checkpoint or partial file holds, taking its options from the\n"
     "file (to its --samples, or to a larger --samples)",
     ON(CMD_RENDER), NULL},
    {OPT_EXR, "--exr", 0, "FILE.exr", "EXR image, one FLOAT channel per quantity",
     ON(CMD_RENDER) | ON(CMD_MERGE), NULL},
    {OPT_CSV, "--csv", 0, "FILE.csv|-",
     "CSV, one row per configuration (advise: per estimator; '-': stdout)",
     ON(CMD_RENDER) | ON(CMD_MERGE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_PNG, "--png", 0, "BASE",
     "bare maps BASE.mean.png and BASE.log10_variance.png, one pixel per configuration,\n"
     "with the estimator's lines (axes and colour bar: tracklab plot)",
     ON(CMD_RENDER) | ON(CMD_MERGE), NULL},
    {OPT_PARTIAL, "--partial", 0, "FILE.tlp",
     "the exact partial result (every accumulator in double), for merge and resume",
     ON(CMD_RENDER) | ON(CMD_MERGE), NULL},
    {OPT_JSON, "--json", 0, "FILE.json|-",
     "the summary (counts, seconds, lookups/s, outputs, metadata; advise: the advice;\n"
     "estimators: every estimator's descriptor) as JSON ('-': stdout)",
     RUNS | ON(CMD_MERGE) | ON(CMD_ADVISE) | ON(CMD_ESTIMATORS), NULL},
    {OPT_OUT, "--out", 0, "PATH",
     "output directory (figure) or file (plot, volumes make; profile: FILE.csv or '-',\n"
     "the default)",
     ON(CMD_FIGURE) | ON(CMD_PLOT) | ON(CMD_VOLUMES) | ON(CMD_PROFILE) | ON(CMD_SWEEP), NULL},
    {OPT_PLOTS, "--plots", 0, "yes|no",
     "compose the figures with the plotting module (default yes where Python is set up)",
     ON(CMD_FIGURE), NULL},
    {OPT_ALLOW_GAPS, "--allow-gaps", 0, NULL,
     "merge parts whose sample ranges leave gaps (recorded in the metadata)", ON(CMD_MERGE), NULL},
    {OPT_REPEAT, "--repeat", 0, "R", "time each side R times and print the median (default 3)",
     ON(CMD_BENCH), NULL},
    {OPT_HOST_THREADS, "--host-threads", 0, "N",
     "OpenMP threads for the C reference (default: all cores)", ON(CMD_BENCH), NULL},
    {OPT_VOLUME, "--volume", 0, "FILE[:GRID]|NAME",
     "the medium: a volume (OpenVDB .vdb, NanoVDB .nvdb or a built-in of 'tracklab\n"
     "volumes'; grid 'density' by default) in place of --profile: one ray of it with\n"
     "--ray (its values kept unless --transmittance is given), or for render without\n"
     "--ray an image, one ray per pixel of the view",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_VIEW, "--view", 0, "+x|-x|+y|-y|+z|-z",
     "the ortho view along a world axis through the volume's trilinear support\n"
     "(default +z)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_RAY, "--ray", 0, "U,V",
     "the view's ray through image point (U, V), fractions of the view from its top\n"
     "left corner (default 0.5,0.5)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_ADVISE), NULL},
    {OPT_DENSITY_SCALE, "--density-scale", 0, "S",
     "extinction is S times the grid's density (default 1)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_MAJORANT_GRID, "--majorant-grid", 0, "N",
     "an image run's majorant grid: N cells per axis over the volume, each bounding mu\n"
     "in it (default 1: one global majorant; N > 1 for estimators on segments); advise\n"
     "on a volume searches 1, 2, 4, ... up to the finest, and N fixes it",
     ON(CMD_RENDER) | ON(CMD_SWEEP) | ON(CMD_ADVISE), NULL},
    {OPT_MAJORANT_SCALE, "--majorant-scale", 0, "S",
     "an image run's mubar: S times the majorant grid's bound (default 1; below 1 it\n"
     "bounds no longer, where the estimator allows that); advise searches it, S fixes it",
     ON(CMD_RENDER) | ON(CMD_SWEEP) | ON(CMD_ADVISE), NULL},
    {OPT_CONTROL, "--control", 0, "none|mean|mid|min",
     "an image run's mu_c from the majorant grid's cell: 0, the mean of mu, (min + max)\n"
     "/ 2 or the minorant (default mean); advise searches it, a kind fixes it",
     ON(CMD_RENDER) | ON(CMD_SWEEP) | ON(CMD_ADVISE), NULL},
    {OPT_LOOKUP, "--lookup", 0, "table|grid",
     "how the kernels look a volume ray's mu up: in its exact table (default; linear or\n"
     "cubic pieces) or by the filter in the voxel grid itself, as renderers do; the closed\n"
     "forms use the table either way, and advise prices the lookups of the one chosen",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_SWEEP) | ON(CMD_ADVISE), NULL},
    {OPT_FILTER, "--filter", 0, "trilinear|nearest",
     "how a point's density comes from the voxels: trilinear interpolation (default, as\n"
     "renderers do) or the nearest voxel (constant in each voxel's cube, jumping at its\n"
     "faces); rays, closed forms, majorant grids and grid lookups all follow it",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_ADVISE) | ON(CMD_SWEEP), NULL},
    {OPT_CAMERA, "--camera", 0, "EYE:TARGET:FOV",
     "a pinhole view in place of --view: the eye and the point it looks at (world\n"
     "x,y,z) and the angle in degrees across the view (up is +y); each ray from the eye,\n"
     "cut to the volume's support (trilinear mu along it is cubic between voxel-centre\n"
     "planes, held exactly as a cubic table; profile refuses to write that as z,mu)",
     ON(CMD_RENDER) | ON(CMD_BENCH) | ON(CMD_PROFILE) | ON(CMD_SWEEP) | ON(CMD_ADVISE), NULL},
    {OPT_CEILING, "--ceiling", 0, NULL,
     "time only the ceiling kernel (a lookup's irreducible work, every lane busy) and\n"
     "print its lookups/s; every bench prints it beside the estimator's kernel",
     ON(CMD_BENCH), NULL},
    {OPT_MAN, "--man", 0, NULL, "print the manual page tracklab(1) in troff", ON(CMD_HELP), NULL},
    {OPT_DRY_RUN, "--dry-run", 0, NULL,
     "check everything (options, outputs, devices, every configuration's precision and\n"
     "the work bound), print the plan as JSON on stdout, and stop: nothing is written",
     ON(CMD_RENDER), NULL},
    {OPT_PREVIEW, "--preview", 0, "FILE.png",
     "also write figure 1 as a small palette PNG there (the README's figure)", ON(CMD_FIGURE),
     NULL},
    {OPT_COMPOSE_ONLY, "--compose-only", 0, NULL,
     "compose the figures from the planes already in --out (render nothing)", ON(CMD_FIGURE), NULL},
    {OPT_BUDGET, "--budget", 0, "SAMPLES|SECONDSs",
     "what each estimator may spend: samples (default 1048576) or seconds ('2s');\n"
     "biased estimators are judged by their MSE at it",
     ON(CMD_ADVISE), NULL},
    {OPT_VERIFY, "--verify", 0, NULL,
     "render every recommendation at the budget and compare with the prediction", ON(CMD_ADVISE),
     NULL},
    {OPT_RECALIBRATE, "--recalibrate", 0, NULL,
     "measure the device's cost models for this kind of medium again instead of taking\n"
     "them from the cache",
     ON(CMD_ADVISE), NULL},
    {OPT_COST_MODEL, "--cost-model", 0, "NS,NS[,NS[,NS]]",
     "nanoseconds per sample, per lookup and (on majorant segments) per segment\n"
     "crossed and per point placed by the walk, for every estimator (a term left\n"
     "out costs nothing) instead of the device's calibrated ones",
     ON(CMD_ADVISE), NULL},
};

static struct option_spec table[OPTION_MAX];
static char names[OPTION_MAX][40], helps[OPTION_MAX][256];
static int table_size;

static void build_table(void)
{
    if (table_size)
        return;
    /* By id, whatever the order of the list above: the parser's values and every lookup
     * index the table by option id. */
    for (size_t i = 0; i < sizeof fixed_options / sizeof fixed_options[0]; i++)
        if (fixed_options[i].name) /* the array's unused tail is zeros */
            table[fixed_options[i].id] = fixed_options[i];
    table_size = OPT_FIXED_COUNT;
    for (int e = 0; e < estimator_count(); e++) {
        const struct estimator *est = estimator_at(e);
        for (int p = 0; p < est->param_count; p++) {
            const struct estimator_param *param = &est->params[p];
            int found = -1;
            for (int i = OPT_FIXED_COUNT; i < table_size; i++)
                if (strcmp(table[i].param, param->name) == 0)
                    found = i;
            if (found < 0 && table_size < OPTION_MAX) {
                found = table_size++;
                char *name = names[found];
                snprintf(name, sizeof names[found], "--%s", param->name);
                for (char *c = name + 2; *c; c++)
                    if (*c == '_')
                        *c = '-';
                table[found] = (struct option_spec){
                    found, name, 0, "LO:HI|V", helps[found], RUNS | ON(CMD_ADVISE), param->name};
                snprintf(helps[found], sizeof helps[found], "%s; estimators:", param->meaning);
            }
            snprintf(helps[found] + strlen(helps[found]),
                     sizeof helps[found] - strlen(helps[found]), " %s", est->name);
        }
    }
}

int option_table(const struct option_spec **out)
{
    build_table();
    *out = table;
    return table_size;
}

int option_for_param(const char *param)
{
    build_table();
    for (int i = OPT_FIXED_COUNT; i < table_size; i++)
        if (strcmp(table[i].param, param) == 0)
            return i;
    return -1;
}

const struct command_spec *command_spec(enum command_id command)
{
    return &commands[command];
}

int command_find(const char *name)
{
    for (int c = 0; c < COMMAND_COUNT; c++)
        if (strcmp(commands[c].name, name) == 0)
            return c;
    return -1;
}

static void print_option(FILE *out, const struct option_spec *o)
{
    char head[80];
    snprintf(head, sizeof head, "%s%c%s%s%s%s", o->short_name ? "-" : "",
             o->short_name ? o->short_name : ' ', o->short_name ? ", " : "  ", o->name,
             o->value ? " " : "", o->value ? o->value : "");
    const char *line = o->help;
    int first = 1;
    while (*line) {
        const char *end = strchr(line, '\n');
        int length = end ? (int)(end - line) : (int)strlen(line);
        if (first && strlen(head) < 30)
            fprintf(out, "  %-30s %.*s\n", head, length, line);
        else if (first)
            fprintf(out, "  %s\n  %-30s %.*s\n", head, "", length, line);
        else
            fprintf(out, "  %-30s %.*s\n", "", length, line);
        first = 0;
        line += length + (end ? 1 : 0);
    }
}

void print_command_help(FILE *out, enum command_id command)
{
    build_table();
    const struct command_spec *c = &commands[command];
    fprintf(out, "usage: tracklab %s %s\n\n%s\n", c->name, c->usage, c->about);
    int any = 0;
    for (int i = 0; i < table_size; i++) {
        if (!(table[i].commands & ON(command)))
            continue;
        if (!any)
            fputs("\noptions:\n", out);
        any = 1;
        print_option(out, &table[i]);
    }
}

void print_usage(FILE *out)
{
    fputs("usage: tracklab COMMAND [OPTIONS]\n\n"
          "Monte Carlo transmittance estimators, measured configuration by configuration\n"
          "over planes of their parameters on OpenCL devices.\n\ncommands:\n",
          out);
    for (int c = 0; c < COMMAND_COUNT; c++)
        fprintf(out, "  %-11s %s\n", commands[c].name, commands[c].summary);
    fputs("\n'tracklab help COMMAND' (or 'tracklab COMMAND --help') describes each command.\n"
          "Exit status: 0 success, 1 runtime failure (no driver, kernel build error, I/O),\n"
          "2 bad options or input (one line saying what is wrong, no output files).\n",
          out);
}

/* troff with its special characters escaped (and a leading ' or . made text). */
static void man_text(FILE *out, const char *text)
{
    if (*text == '\'' || *text == '.')
        fputs("\\&", out);
    for (const char *c = text; *c; c++) {
        if (*c == '\\')
            fputs("\\e", out);
        else if (*c == '-')
            fputs("\\-", out);
        else if (*c == '\n')
            fputc(' ', out);
        else
            fputc(*c, out);
    }
}

void print_man_page(FILE *out)
{
    build_table();
    fprintf(out, ".TH TRACKLAB 1 \"\" \"tracklab %s\" \"User Commands\"\n", TRACKLAB_VERSION);
    fputs(".SH NAME\ntracklab \\- Monte Carlo transmittance estimators on OpenCL devices\n"
          ".SH SYNOPSIS\n.B tracklab\n.I COMMAND\n[\\fIOPTIONS\\fR]\n.SH DESCRIPTION\n",
          out);
    man_text(out, "Measures transmittance estimators (residual ratio tracking, delta tracking, "
                  "power series, ray marching and more) configuration by configuration over "
                  "planes of their parameters, and writes EXR, CSV, PNG and JSON outputs with "
                  "the closed forms where they exist.");
    fputs("\n.SH COMMANDS\n", out);
    for (int c = 0; c < COMMAND_COUNT; c++) {
        fprintf(out, ".TP\n.B %s %s\n", commands[c].name, "");
        man_text(out, commands[c].about);
        fputc('\n', out);
    }
    fputs(".SH OPTIONS\n", out);
    for (int i = 0; i < table_size; i++) {
        fputs(".TP\n.B ", out);
        if (table[i].short_name)
            fprintf(out, "\\-%c, ", table[i].short_name);
        man_text(out, table[i].name);
        if (table[i].value) {
            fputs(" \\fI", out);
            man_text(out, table[i].value);
            fputs("\\fR", out);
        }
        fputc('\n', out);
        man_text(out, table[i].help);
        fputs(" (", out);
        int first = 1;
        for (int c = 0; c < COMMAND_COUNT; c++)
            if (table[i].commands & ON(c) && c != CMD_HELP && c != CMD_VERSION) {
                fprintf(out, "%s%s", first ? "" : ", ", commands[c].name);
                first = 0;
            }
        fputs(")\n", out);
    }
    fputs(".SH EXIT STATUS\n0 success; 1 runtime failure (no OpenCL driver, kernel build error, "
          "I/O error such as a full disk); 2 bad options or input.\n"
          ".SH SEE ALSO\nThe README of the project, and \\fBtracklab estimators\\fR, "
          "\\fBtracklab columns\\fR.\n",
          out);
}
