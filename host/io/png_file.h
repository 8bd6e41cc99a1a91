#ifndef TL_PNG_FILE_H
#define TL_PNG_FILE_H

#include <stddef.h>

/* Writing 8-bit RGB PNG files through libpng (the bare maps, io/png_map.h); the tests read
   them back with tests/png_reader.c. */

struct png_rgb_image {
    const unsigned char *pixels; /* 8-bit RGB, row 0 first */
    int width, height, stride;   /* stride: pixels from one row's start to the next */
};

struct png_text_chunks { /* tEXt chunks, written before the image data */
    const char *const *keys;
    const char *const *values;
    int count;
};

/* Writes the image to path. Returns 0, or -1 with a one-line message; a failure
   removes what was written, unless path is not a regular file (a device is left
   alone). */
int png_file_write_rgb(const char *path, const struct png_rgb_image *image,
                       const struct png_text_chunks *chunks, char *error, size_t error_size);

#endif
