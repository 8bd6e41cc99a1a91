/* Shortest round-trip numbers, quoting of bytes in messages, typo suggestions, names clean
 * enough for metadata, and JSON written then read back. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "core/text.h"
#include "io/json.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static void test_shortest(void)
{
    static const struct {
        double value;
        const char *text;
    } cases[] = {{0.1, "0.1"},
                 {0.25, "0.25"},
                 {1e300, "1e+300"},
                 {-2.5e-7, "-2.5e-07"},
                 {123456.0, "123456"},
                 {1.0 / 3.0, "0.3333333333333333"},
                 {0.0, "0"},
                 {100.0, "100"},
                 {5e-324, "5e-324"},
                 {1e16, "1e+16"},
                 {0.000123, "0.000123"},
                 {2.0 / 3.0, "0.6666666666666666"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char out[40];
        format_shortest(out, cases[i].value);
        CHECK(strcmp(out, cases[i].text) == 0, "%.17g: '%s', want '%s'", cases[i].value, out,
              cases[i].text);
    }
    char out[40];
    format_shortest(out, NAN);
    CHECK(strcmp(out, "nan") == 0, "NaN: %s", out);
    format_shortest(out, -INFINITY);
    CHECK(strcmp(out, "-inf") == 0, "-inf: %s", out);
    /* Every double reads back exactly, and never with more digits than %.17g needs. */
    uint64_t state = 1;
    int bad = 0;
    for (int i = 0; i < 200000; i++) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        double v;
        uint64_t bits = state ^ (state >> 17);
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v))
            continue;
        format_shortest(out, v);
        bad += strtod(out, NULL) != v;
    }
    CHECK(bad == 0, "%d doubles do not read back", bad);

    /* And with no more significant digits than the fewest that read back (found by trying
     * every precision of %.*e), over random doubles, short decimals, powers of two, and
     * computed values of either sign between 1e-8 and 1e8, as a CSV holds (which the
     * read-back check decides without strtod). */
    int longer = 0, unread = 0, mismatched = 0;
    for (int i = 0; i < 40000; i++) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        double v;
        if (i % 4 == 0) {
            uint64_t bits = state ^ (state >> 17);
            memcpy(&v, &bits, sizeof v);
        } else if (i % 4 == 1) {
            v = (double)(state >> 40) / 1000.0;
        } else if (i % 4 == 2) {
            v = ldexp(1.0, (int)(state >> 53) % 2000 - 1000);
        } else {
            double unit = (double)(state >> 11) * 0x1p-53;
            v = (state & 1 ? -1.0 : 1.0) * pow(10.0, 16.0 * unit - 8.0);
        }
        if (!isfinite(v) || v == 0.0)
            continue;
        int fewest = 1;
        char trial[40];
        while (fewest < 17) {
            snprintf(trial, sizeof trial, "%.*e", fewest - 1, v);
            if (strtod(trial, NULL) == v)
                break;
            fewest++;
        }
        format_shortest(out, v);
        unread += strtod(out, NULL) != v;
        /* Where all 17 digits are needed, they are those of %.16e. */
        char seventeen[40], significant[40];
        snprintf(seventeen, sizeof seventeen, "%.16e", fabs(v));
        memmove(seventeen + 1, seventeen + 2, strlen(seventeen + 1));
        *strchr(seventeen, 'e') = '\0';
        size_t n = 0;
        for (const char *c = out; *c && *c != 'e'; c++)
            if (*c >= '0' && *c <= '9' && (n > 0 || *c != '0'))
                significant[n++] = *c;
        significant[n] = '\0';
        mismatched += strlen(significant) == 17 && strcmp(significant, seventeen) != 0;
        int digits = 0, leading = 1;
        for (const char *c = out; *c && *c != 'e'; c++)
            if (*c >= '0' && *c <= '9' && !(leading && *c == '0')) {
                digits++;
                leading = 0;
            }
        /* trailing zeros of an integer written out in full are not significant */
        for (const char *c = strchr(out, 'e') ? strchr(out, 'e') : out + strlen(out);
             !strchr(out, '.') && c > out && c[-1] == '0' && digits > fewest; c--)
            digits--;
        longer += digits > fewest;
    }
    CHECK(unread == 0, "%d doubles do not read back", unread);
    CHECK(mismatched == 0, "%d doubles written with other 17 digits than %%.16e", mismatched);
    CHECK(longer == 0, "%d doubles written with more digits than they need", longer);
}

static void test_quoting_and_suggestions(void)
{
    CHECK(strcmp(text_quoted("a\x1b[31mb"), "a\\x1b[31mb") == 0, "escape: %s",
          text_quoted("a\x1b[31mb"));
    CHECK(strcmp(text_quoted("plain/path.csv"), "plain/path.csv") == 0, "plain");
    const char *words[] = {"render", "figure", "bench", "merge"};
    CHECK(closest_word("rendr", words, 4) && strcmp(closest_word("rendr", words, 4), "render") == 0,
          "rendr -> render");
    CHECK(closest_word("xyz", words, 4) == NULL, "no suggestion for xyz");
}

static void test_clean_utf8(void)
{
    static const char *const clean[] = {"",
                                        "plain/path.csv",
                                        "caf\xc3\xa9.csv",
                                        "\xe2\x82\xac",
                                        "\xf0\x9f\x98\x80",
                                        "\xf4\x8f\xbf\xbf"};
    static const char *const unclean[] = {
        "latin1-\xe9.csv",  /* a lone continuation-less lead byte */
        "\x80",             /* a continuation byte first */
        "\xe2\x82",         /* cut short */
        "\xc0\xaf",         /* overlong '/' */
        "\xe0\x80\xaf",     /* overlong, three bytes */
        "\xed\xa0\x80",     /* a surrogate */
        "\xf4\x90\x80\x80", /* beyond U+10FFFF */
        "\xf8\x88\x80\x80\x80",
        "a\nb",
        "tab\there",
        "del\x7f",
        "\xc2\x85", /* a C1 control (NEL) */
    };
    for (size_t i = 0; i < sizeof clean / sizeof clean[0]; i++)
        CHECK(text_is_clean_utf8(clean[i]), "'%s' is clean UTF-8", text_quoted(clean[i]));
    for (size_t i = 0; i < sizeof unclean / sizeof unclean[0]; i++)
        CHECK(!text_is_clean_utf8(unclean[i]), "'%s' is not", text_quoted(unclean[i]));
    CHECK(strcmp(text_number(0.99999999999999989), "0.9999999999999999") == 0, "text_number: %s",
          text_number(0.99999999999999989));
}

static void test_json_round_trip(void)
{
    char *text = NULL;
    size_t length = 0;
    FILE *f = open_memstream(&text, &length);
    struct json_writer w;
    json_begin(&w, f);
    json_string(&w, "name", "quote \" and \\ and\nnewline");
    json_real(&w, "third", 1.0 / 3.0);
    json_integer(&w, "big", INT64_C(1) << 52);
    json_boolean(&w, "yes", 1);
    json_real(&w, "missing", NAN);
    json_array(&w, "list");
    json_real(&w, NULL, 0.5);
    json_real(&w, NULL, -2.0);
    json_close(&w);
    json_end(&w);
    fclose(f);
    struct json_object o;
    char error[256];
    CHECK(json_parse(text, length, &o, error, sizeof error) == 0, "parse: %s", error);
    const struct json_member *m = json_get(&o, "name");
    CHECK(m && m->kind == JSON_STRING && strcmp(m->string, "quote \" and \\ and\nnewline") == 0,
          "string");
    m = json_get(&o, "third");
    CHECK(m && m->number == 1.0 / 3.0, "the real reads back exactly");
    m = json_get(&o, "big");
    CHECK(m && m->number == 4503599627370496.0, "integer");
    m = json_get(&o, "missing");
    CHECK(m && m->kind == JSON_NULL, "NaN is null");
    m = json_get(&o, "list");
    CHECK(m && m->kind == JSON_ARRAY && m->count == 2 && m->numbers[1] == -2.0, "array");
    json_object_free(&o);
    free(text);
    CHECK(json_parse("{\"a\": ", 6, &o, error, sizeof error) != 0, "a truncated object fails");
    json_object_free(&o);
}

/* Malformed inputs: each refused with the byte offset of the fault. */
static void test_json_malformed(void)
{
    static const struct {
        const char *text, *what;
        long offset;
    } cases[] = {
        {"{\"a\": 1 \"b\": 2}", "expected ',' or '}'", 8},
        {"{\"a\": 1,}", "expected a string", 8},
        {"{\"a\": [1 2]}", "expected ',' or ']' in an array", 9},
        {"{\"a\": [1,]}", "expected a number in an array", 9},
        {"{\"a\": 1} x", "text after the object", 9},
        {"{\"a\": 1, \"a\": 2}", "a duplicate key", 9},
        {"{\"a\": 01}", "expected ',' or '}'", 7},
        {"{\"a\": 1.}", "expected a digit after the decimal point", 8},
        {"{\"a\": .5}", "expected a value", 6},
        {"{\"a\": +1}", "expected a value", 6},
        {"{\"a\": 1e}", "expected a digit in the exponent", 8},
        {"{\"a\": \"x\\q\"}", "an unknown escape in a string", 9},
        {"{\"a\": \"\\u12G4\"}", "a \\u escape needs four hex digits", 11},
        {"{\"a\": \"\\udc00\"}", "a lone low surrogate", 13},
        {"{\"a\": \"tab\there\"}", "a control character in a string", 10},
        {"{\"a\": \"open}", "an unterminated string", 12},
        {"{\"a\" 1}", "expected ':'", 5},
        {"{\"a\": tru}", "expected a value", 6},
        {"{\"a\": {}}", "a nested object", 6},
        {"\v{}", "expected an object", 0},
        {"[1]", "expected an object", 0},
        {"{\"a\": ", "expected a value", 6},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        struct json_object o;
        char error[256], want[128];
        int status = json_parse(cases[i].text, strlen(cases[i].text), &o, error, sizeof error);
        snprintf(want, sizeof want, "JSON: %s", cases[i].what);
        char at[32];
        snprintf(at, sizeof at, " at byte %ld", cases[i].offset);
        CHECK(status != 0 && strstr(error, want) && strstr(error, at), "'%s': %s, want %s%s",
              cases[i].text, status ? error : "accepted", want, at);
        json_object_free(&o);
    }
    /* What RFC 8259 allows is read: escapes, a surrogate pair as UTF-8, exponents, empty
     * arrays and objects, whitespace around everything. */
    const char *good = " {\"s\": \"\\/\\b\\f\\u00e9\\ud83d\\ude00\", \"n\": -0.5e+2, \"e\": [],"
                       " \"z\": 0 }\r\n";
    struct json_object o;
    char error[256];
    CHECK(json_parse(good, strlen(good), &o, error, sizeof error) == 0, "valid JSON: %s", error);
    const struct json_member *m = json_get(&o, "s");
    CHECK(m && strcmp(m->string, "/\b\f\xc3\xa9\xf0\x9f\x98\x80") == 0, "escapes as UTF-8");
    m = json_get(&o, "n");
    CHECK(m && m->number == -50.0, "-0.5e+2");
    m = json_get(&o, "e");
    CHECK(m && m->kind == JSON_ARRAY && m->count == 0, "an empty array");
    json_object_free(&o);
    CHECK(json_parse("{}", 2, &o, error, sizeof error) == 0 && o.count == 0, "{}");
    json_object_free(&o);
}

int main(void)
{
    test_shortest();
    test_quoting_and_suggestions();
    test_clean_utf8();
    test_json_round_trip();
    test_json_malformed();
    return check_summary();
}
