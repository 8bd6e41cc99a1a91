#include "core/text.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { QUOTE_BUFFERS = 4, QUOTE_LIMIT = 200 };

const char *text_quoted(const char *text)
{
    static char buffers[QUOTE_BUFFERS][QUOTE_LIMIT * 4 + 8];
    static int next;
    char *out = buffers[next++ % QUOTE_BUFFERS];
    size_t n = 0;
    for (const unsigned char *c = (const unsigned char *)text; *c; c++) {
        if (n >= QUOTE_LIMIT) {
            strcpy(out + n, "...");
            return out;
        }
        if (*c >= 0x20 && *c < 0x7f && *c != '\\')
            out[n++] = (char)*c;
        else
            n += (size_t)sprintf(out + n, "\\x%02x", *c);
    }
    out[n] = '\0';
    return out;
}

/* The decimal with `count` significant digits (from `digits`), decimal exponent `exponent`:
 * fixed notation for -4 <= exponent < 16 (as Python's repr), else d.ddde+XX. */
static int write_digits(char *out, int negative, const char *digits, int count, int exponent)
{
    char *p = out;
    if (negative)
        *p++ = '-';
    if (exponent < -4 || exponent >= 16) {
        *p++ = digits[0];
        if (count > 1) {
            *p++ = '.';
            memcpy(p, digits + 1, (size_t)count - 1);
            p += count - 1;
        }
        int magnitude = exponent < 0 ? -exponent : exponent;
        *p++ = 'e';
        *p++ = exponent < 0 ? '-' : '+';
        if (magnitude >= 100)
            *p++ = (char)('0' + magnitude / 100);
        *p++ = (char)('0' + magnitude / 10 % 10);
        *p++ = (char)('0' + magnitude % 10);
    } else if (exponent < 0) {
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -exponent - 1; i++)
            *p++ = '0';
        memcpy(p, digits, (size_t)count);
        p += count;
    } else {
        for (int i = 0; i < count || i <= exponent; i++) {
            if (i == exponent + 1)
                *p++ = '.';
            *p++ = i < count ? digits[i] : '0';
        }
    }
    *p = '\0';
    return (int)(p - out);
}

/* digits cut to count digits, rounded up (up = 1) or down; returns the exponent after a
 * carry (99.. rounded up to 100..). */
static int cut_digits(const char *digits, int count, int exponent, int up, char *out)
{
    memcpy(out, digits, (size_t)count);
    if (!up)
        return exponent;
    int i = count - 1;
    while (i >= 0 && out[i] == '9')
        out[i--] = '0';
    if (i >= 0) {
        out[i]++;
        return exponent;
    }
    memmove(out + 1, out, (size_t)count - 1);
    out[0] = '1';
    return exponent + 1;
}

static int bit_length(unsigned __int128 x)
{
    uint64_t high = (uint64_t)(x >> 64), low = (uint64_t)x;
    return high ? 128 - __builtin_clzll(high) : low ? 64 - __builtin_clzll(low) : 0;
}

static unsigned __int128 times_power_of_five(unsigned __int128 x, int power)
{
    for (int i = 0; i < power; i++)
        x *= 5;
    return x;
}

/* The sign of n 10^p - x 2^r, exactly, in 128-bit integers (n < 2^57, x < 2^56, |p| <= 30),
 * or 2 where a shift would not fit. */
static int compare_decimal(uint64_t n, int p, uint64_t x, int r)
{
    unsigned __int128 left = p >= 0 ? times_power_of_five(n, p) : n;
    unsigned __int128 right = p >= 0 ? x : times_power_of_five(x, -p);
    int shift = p - r; /* the power of two left over on the left */
    if (shift >= 0 && bit_length(left) + shift <= 127)
        left <<= shift;
    else if (shift < 0 && bit_length(right) - shift <= 127)
        right <<= -shift;
    else
        return 2;
    return (left > right) - (left < right);
}

/* Whether the decimal digits[0..count) x 10^(exponent - count + 1), of value's sign, reads
 * back as value, as strtod of its text would say: whether it lies between the midpoints to
 * value's neighbours (on one, strtod takes the even mantissa), decided exactly in 128-bit
 * integers for powers of ten up to 10^30 either way and normal values, by strtod else. */
static int reads_back(const char *digits, int count, int exponent, double value, const char *text)
{
    uint64_t n = 0;
    for (int i = 0; i < count; i++)
        n = 10 * n + (uint64_t)(digits[i] - '0');
    int p = exponent - count + 1, binary;
    double magnitude = fabs(value);
    uint64_t m = (uint64_t)ldexp(frexp(magnitude, &binary), 53); /* value = m 2^(binary - 53) */
    if (p < -30 || p > 30 || !(magnitude >= DBL_MIN) || binary > 1000)
        return strtod(text, NULL) == value;
    /* The midpoints as multiples of 2^(binary - 55): the gap below a power of two is half. */
    uint64_t upper = 4 * m + 2, lower = m == (uint64_t)1 << 52 ? 4 * m - 1 : 4 * m - 2;
    int above_lower = compare_decimal(n, p, lower, binary - 55);
    int below_upper = compare_decimal(n, p, upper, binary - 55);
    if (above_lower == 2 || below_upper == 2)
        return strtod(text, NULL) == value;
    int even = (m & 1) == 0;
    return (above_lower > 0 || (above_lower == 0 && even)) &&
           (below_upper < 0 || (below_upper == 0 && even));
}

/* Whether some count-digit decimal next to the digits reads back as value: the nearer of
 * the two neighbours first (the 17 digits are themselves rounded, so the other can be the
 * one). Writes it into out. */
static int fits(char *out, double value, int negative, const char *digits, int count, int exponent)
{
    char rounded[18];
    int nearer = count < 17 && digits[count] >= '5';
    /* Only a dropped part of 50..0 or 49..9 can be a rounded tie. */
    int tie = count < 17 && (digits[count] == '5' || digits[count] == '4');
    for (int i = count + 1; tie && i < 17; i++)
        tie = digits[i] == (digits[count] == '5' ? '0' : '9');
    for (int attempt = 0; attempt < (tie ? 2 : 1); attempt++) {
        int up = attempt == 0 ? nearer : !nearer;
        int e = cut_digits(digits, count, exponent, up, rounded);
        write_digits(out, negative, rounded, count, e);
        if (reads_back(rounded, count, e, value, out))
            return 1;
    }
    return 0;
}

/* The 17 significant digits of |value| rounded to nearest, ties to even (what %.16e
 * writes), and the decimal exponent of the first: exactly, in 128-bit integers, where
 * |value| = m 2^q (m of 53 bits) times or over the power of ten fits them (1e-16 to 1e30,
 * where nearly all of a CSV's values lie), else by snprintf. */
static int seventeen_digits(double value, char digits[18])
{
    double magnitude = fabs(value);
    int exponent = (int)floor(log10(magnitude));
    int binary;
    uint64_t m = (uint64_t)ldexp(frexp(magnitude, &binary), 53);
    int q = binary - 53;
    const unsigned __int128 low = (unsigned __int128)10000000000000000u, high = 10 * low;
    for (int attempt = 0; attempt < 2 && exponent >= -16 && exponent <= 30; attempt++) {
        /* D = m 2^q / 10^k, k = exponent - 16, as an integer part and a remainder over a
         * denominator, both powers of two and five so that nothing is rounded. */
        int k = exponent - 16, shift = q - k;
        unsigned __int128 numerator = times_power_of_five(m, -k);
        unsigned __int128 denominator = times_power_of_five(1, k);
        /* Room for the shift, and for twice the remainder; a denominator of 2^s alone (the
         * values below 1e17) divides by shifting. */
        unsigned __int128 whole, rest;
        if (shift >= 0 && bit_length(numerator) + shift <= 127) {
            numerator <<= shift;
            whole = numerator / denominator;
            rest = numerator % denominator;
        } else if (shift < 0 && bit_length(denominator) - shift <= 126) {
            denominator <<= -shift;
            whole = k <= 0 ? numerator >> -shift : numerator / denominator;
            rest = k <= 0 ? numerator & (denominator - 1) : numerator % denominator;
        } else {
            break;
        }
        if (whole < low || whole >= high) { /* the estimate of the exponent was one off */
            exponent += whole < low ? -1 : 1;
            continue;
        }
        int up = 2 * rest > denominator || (2 * rest == denominator && (whole & 1));
        uint64_t decimal = (uint64_t)whole + (uint64_t)up;
        if (decimal == (uint64_t)high) {
            decimal = (uint64_t)low;
            exponent++;
        }
        for (int i = 16; i >= 0; i--, decimal /= 10)
            digits[i] = (char)('0' + (int)(decimal % 10));
        digits[17] = '\0';
        return exponent;
    }
    char text[40];
    snprintf(text, sizeof text, "%.16e", magnitude);
    digits[0] = text[0];
    memcpy(digits + 1, text + 2, 16);
    digits[17] = '\0';
    return atoi(strchr(text, 'e') + 1);
}

int format_shortest(char *out, double value)
{
    if (isnan(value))
        return sprintf(out, "nan");
    if (isinf(value))
        return sprintf(out, value > 0 ? "inf" : "-inf");
    if (value == 0.0)
        return sprintf(out, signbit(value) ? "-0" : "0");
    /* 17 significant digits always read back exactly; find the fewest that still do. Most
     * computed doubles need 16 or 17 (one trial settles 17), numbers people typed far
     * fewer (a search below 15). */
    char digits[18], trial[40];
    int negative = signbit(value) != 0;
    int exponent = seventeen_digits(value, digits);
    int significant = 17;
    while (significant > 1 && digits[significant - 1] == '0')
        significant--;
    int lo = 1, hi = significant; /* hi digits read back, as out holds */
    write_digits(out, negative, digits, significant, exponent);
    /* If fewer digits read back, so does the nearer 16-digit cut, except where the value's
     * rounding interval is lopsided (a power of two), which skips no trial. */
    int exponent2;
    int lopsided = frexp(fabs(value), &exponent2) == 0.5;
    if (hi == 17 && !lopsided) {
        if (!fits(trial, value, negative, digits, 16, exponent))
            return (int)strlen(out);
        hi = 16;
        strcpy(out, trial);
    }
    if (hi == 16 && !lopsided) {
        if (!fits(trial, value, negative, digits, 15, exponent))
            return (int)strlen(out);
        hi = 15;
        strcpy(out, trial);
    }
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (fits(trial, value, negative, digits, mid, exponent)) {
            hi = mid;
            strcpy(out, trial);
        } else {
            lo = mid + 1;
        }
    }
    return (int)strlen(out);
}

static int edit_distance(const char *a, const char *b)
{
    size_t n = strlen(b);
    if (n > 63)
        return 99;
    int row[64];
    for (size_t j = 0; j <= n; j++)
        row[j] = (int)j;
    for (size_t i = 1; a[i - 1]; i++) {
        int diagonal = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= n; j++) {
            int above = row[j];
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int best = diagonal + cost;
            if (row[j] + 1 < best)
                best = row[j] + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diagonal = above;
        }
    }
    return row[n];
}

const char *closest_word(const char *word, const char *const *candidates, int count)
{
    const char *best = NULL;
    int best_distance = 99;
    for (int i = 0; i < count; i++) {
        int d = edit_distance(word, candidates[i]);
        if (d < best_distance) {
            best_distance = d;
            best = candidates[i];
        }
    }
    /* A typo is one or two edits, and less than half the word. */
    int length = (int)strlen(word);
    return best && best_distance <= 2 && 2 * best_distance < length ? best : NULL;
}

const char *text_number(double value)
{
    static char buffers[QUOTE_BUFFERS][40];
    static int next;
    char *out = buffers[next++ % QUOTE_BUFFERS];
    format_shortest(out, value);
    return out;
}

int text_is_clean_utf8(const char *text)
{
    const unsigned char *c = (const unsigned char *)text;
    while (*c) {
        if (*c < 0x20 || *c == 0x7f)
            return 0;
        int length = *c < 0x80             ? 1
                     : (*c & 0xe0) == 0xc0 ? 2
                     : (*c & 0xf0) == 0xe0 ? 3
                     : (*c & 0xf8) == 0xf0 ? 4
                                           : 0;
        if (length == 0)
            return 0;
        unsigned long code = length == 1 ? *c : *c & (0x7f >> length);
        for (int k = 1; k < length; k++) {
            if ((c[k] & 0xc0) != 0x80)
                return 0; /* also stops at the terminating NUL */
            code = code << 6 | (c[k] & 0x3f);
        }
        static const unsigned long smallest[] = {0, 0, 0x80, 0x800, 0x10000};
        if (code < smallest[length] || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff) ||
            (code >= 0x80 && code < 0xa0))
            return 0; /* overlong, beyond Unicode, a surrogate, a C1 control */
        c += length;
    }
    return 1;
}
