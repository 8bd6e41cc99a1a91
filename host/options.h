/* Command-line parsing helpers; every malformed value is a usage error naming the option. */
#ifndef TL_OPTIONS_H
#define TL_OPTIONS_H

#include "plane.h"

#include <stdint.h>

struct arguments {
    int count;
    char **values;
    int next;            /* index of the next unread argument */
    const char *command; /* for messages: "render" */
};

/* If argument `next` is the option name (as "--name VALUE" or "--name=VALUE"), consumes it,
 * stores its value and returns 1. An option given without its value is a usage error. */
int take_option(struct arguments *args, const char *name, const char **value);

/* The same for a flag without a value. */
int take_flag(struct arguments *args, const char *name);

/* Reports the unrecognised argument `next`. */
void reject_argument(const struct arguments *args);

double parse_real(const char *option, const char *text);
uint64_t parse_count(const char *option, const char *text, uint64_t min, uint64_t max);
struct axis_range parse_range(const char *option, const char *text);
/* 0 < T < 1, or "none" (returned as 0: keep a CSV profile's values). */
double parse_transmittance(const char *text);
void parse_size(const char *option, const char *text, int *width, int *height);

#endif
