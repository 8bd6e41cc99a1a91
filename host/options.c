#include "options.h"

#include "fail.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { MAX_PLANE_SIDE = 16384 };

int take_option(struct arguments *args, const char *name, const char **value)
{
    const char *arg = args->values[args->next];
    size_t length = strlen(name);
    if (strncmp(arg, name, length) != 0)
        return 0;
    if (arg[length] == '=') {
        *value = arg + length + 1;
        args->next++;
        return 1;
    }
    if (arg[length] != '\0')
        return 0;
    if (args->next + 1 >= args->count)
        tl_usage_error("%s needs a value: see 'tracklab %s --help'", name, args->command);
    *value = args->values[args->next + 1];
    args->next += 2;
    return 1;
}

int take_flag(struct arguments *args, const char *name)
{
    if (strcmp(args->values[args->next], name) != 0)
        return 0;
    args->next++;
    return 1;
}

void reject_argument(const struct arguments *args)
{
    tl_usage_error("unknown argument '%s' for 'tracklab %s': see 'tracklab %s --help'",
                   args->values[args->next], args->command, args->command);
}

/* Parsers of a part of an option's value report the whole value. */
static double parse_real_part(const char *option, const char *text, const char *whole)
{
    char *end;
    errno = 0;
    double value = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(value))
        tl_usage_error("%s '%s' is not a finite number", option, whole);
    return value;
}

static uint64_t parse_count_part(const char *option, const char *text, const char *whole,
                                 uint64_t min, uint64_t max)
{
    char *end;
    errno = 0;
    /* strtoull accepts "-1" and wraps it: insist on a digit first. */
    unsigned long long value = strtoull(text, &end, 10);
    if (!isdigit((unsigned char)text[0]) || *end != '\0' || errno == ERANGE || value < min ||
        value > max)
        tl_usage_error("%s '%s' must be a whole number from %llu to %llu", option, whole,
                       (unsigned long long)min, (unsigned long long)max);
    return value;
}

double parse_real(const char *option, const char *text)
{
    return parse_real_part(option, text, text);
}

uint64_t parse_count(const char *option, const char *text, uint64_t min, uint64_t max)
{
    return parse_count_part(option, text, text, min, max);
}

double parse_transmittance(const char *text)
{
    if (strcmp(text, "none") == 0)
        return 0.0;
    double t = parse_real("--transmittance", text);
    if (!(t > 0.0 && t < 1.0))
        tl_usage_error("--transmittance %s must lie strictly between 0 and 1 (or be 'none')", text);
    return t;
}

/* Splits "A<separator>B" into a copy of A and a pointer to B; NULL if malformed. */
static const char *split_pair(const char *text, char separator, char *first, size_t size)
{
    const char *mark = strchr(text, separator);
    if (!mark || mark == text || (size_t)(mark - text) >= size || mark[1] == '\0')
        return NULL;
    memcpy(first, text, (size_t)(mark - text));
    first[mark - text] = '\0';
    return mark + 1;
}

struct axis_range parse_range(const char *option, const char *text)
{
    char lo[64];
    const char *hi = split_pair(text, ':', lo, sizeof lo);
    if (!hi)
        tl_usage_error("%s '%s' must be LO:HI, for example 0:4", option, text);
    struct axis_range range = {parse_real_part(option, lo, text),
                               parse_real_part(option, hi, text)};
    if (!(range.lo < range.hi))
        tl_usage_error("%s '%s' needs LO < HI", option, text);
    return range;
}

void parse_size(const char *option, const char *text, int *width, int *height)
{
    char first[32];
    const char *second = split_pair(text, 'x', first, sizeof first);
    if (!second)
        tl_usage_error("%s '%s' must be WIDTHxHEIGHT, for example 256x256", option, text);
    *width = (int)parse_count_part(option, first, text, 1, MAX_PLANE_SIDE);
    *height = (int)parse_count_part(option, second, text, 1, MAX_PLANE_SIDE);
}
