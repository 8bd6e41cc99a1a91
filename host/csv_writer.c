#include "csv_writer.h"

#include "fail.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

static const char HEADER[] = "ix,iy,mu_c,mubar,samples,mean,variance,cost,ref_mean,ref_variance,"
                             "ref_relsd_variance,zscore,bounding,nonnegative\n";

void csv_write_plane(const char *path, const struct plane_result *r)
{
    FILE *file = fopen(path, "w");
    if (!file)
        tl_runtime_error("cannot write %s: %s", path, strerror(errno));
    fputs(HEADER, file);
    for (int iy = 0; iy < r->plane.height; iy++) {
        for (int ix = 0; ix < r->plane.width; ix++) {
            int i = iy * r->plane.width + ix;
            const struct rrt_reference *ref = &r->reference[i];
            fprintf(file,
                    "%d,%d,%.17g,%.17g,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d\n", ix,
                    iy, plane_mu_c(&r->plane, iy), plane_mubar(&r->plane, ix),
                    (unsigned long long)r->stats[i].count, r->stats[i].mean, result_variance(r, i),
                    result_cost(r, i), ref->mean, ref->variance, ref->relsd_variance,
                    result_zscore(r, i), ref->bounding, ref->nonnegative);
        }
    }
    /* A full disk shows up at the latest when the buffer is flushed or the file closed. */
    int failed = ferror(file) || fflush(file) != 0;
    int error = errno;
    if (fclose(file) != 0 && !failed) {
        failed = 1;
        error = errno;
    }
    if (failed)
        tl_runtime_error("cannot write %s: %s", path, strerror(error));
}
