#include "fail.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void tl_fail(int status, const char *format, ...)
{
    va_list args;
    va_start(args, format);
    fputs("tracklab: ", stderr);
    vfprintf(stderr, format, args);
    fputc('\n', stderr);
    va_end(args);
    exit(status);
}
