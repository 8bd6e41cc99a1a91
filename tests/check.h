/* Minimal checking for the C unit tests: each failed check prints one line, and
 * check_summary prints "N passed, M failed" and gives main's exit status. */
#ifndef TL_TEST_CHECK_H
#define TL_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

static int checks_passed, checks_failed;

#define CHECK(condition, ...)                                                                      \
    do {                                                                                           \
        if (condition) {                                                                           \
            checks_passed++;                                                                       \
        } else {                                                                                   \
            checks_failed++;                                                                       \
            fprintf(stderr, "%s:%d: FAIL: ", __FILE__, __LINE__);                                  \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)

#define CHECK_CLOSE(got, want, relative)                                                           \
    CHECK(fabs((got) - (want)) <= (relative)*fabs(want), "%s = %.17g, want %.17g (rel %g)", #got,  \
          (double)(got), (double)(want), (double)(relative))

static inline int check_summary(void)
{
    printf("%d passed, %d failed\n", checks_passed, checks_failed);
    return checks_failed ? 1 : 0;
}

#endif
