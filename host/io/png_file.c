#define _POSIX_C_SOURCE 200809L /* fstat, fileno */

#include "io/png_file.h"
#include "io/png_library.h"

#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <png.h>

/* Sets the message, when there is room for one, and returns -1. */
int png_file_fail(char *error, size_t error_size, const char *format, ...)
{
    va_list args;
    va_start(args, format);
    if (error != NULL && error_size > 0)
        vsnprintf(error, error_size, format, args);
    va_end(args);
    return -1;
}

/* ---- libpng plumbing ----
   libpng reports errors by longjmp. Everything that must survive the jump lives
   in a state struct owned by the caller of the function that calls setjmp, so
   it is never indeterminate. */

void png_library_error(png_structp png, png_const_charp message)
{
    char *buffer = png_get_error_ptr(png);
    snprintf(buffer, LIBPNG_MESSAGE_SIZE, "%s", message);
    png_longjmp(png, 1);
}

void png_library_warning(png_structp png, png_const_charp message)
{
    (void)png;
    (void)message; /* warnings do not affect the result; keep stderr quiet */
}

struct png_write_state {
    FILE *file;
    int regular_file; /* only a regular file is removed on failure, never a device
                       */
    png_structp png;
    png_infop info;
    png_textp texts;
    char message[LIBPNG_MESSAGE_SIZE];
};

static png_textp make_png_texts(const struct png_text_chunks *chunks)
{
    png_textp texts = calloc(chunks->count > 0 ? (size_t)chunks->count : 1, sizeof *texts);
    if (texts == NULL)
        return NULL;
    for (int i = 0; i < chunks->count; i++) {
        texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
        texts[i].key = (png_charp)chunks->keys[i]; /* libpng copies, never writes */
        texts[i].text = (png_charp)chunks->values[i];
    }
    return texts;
}

static int write_png_guarded(struct png_write_state *state, const struct png_rgb_image *image,
                             int text_count)
{
    if (setjmp(png_jmpbuf(state->png)))
        return -1;
    png_init_io(state->png, state->file);
    png_set_IHDR(state->png, state->info, (png_uint_32)image->width, (png_uint_32)image->height, 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    if (text_count > 0)
        png_set_text(state->png, state->info, state->texts, text_count);
    png_write_info(state->png, state->info);
    size_t row_bytes = (size_t)image->stride * 3;
    for (int y = 0; y < image->height; y++)
        png_write_row(state->png, image->pixels + (size_t)y * row_bytes);
    png_write_end(state->png, state->info);
    return 0;
}

static int open_for_writing(struct png_write_state *state, const char *path)
{
    struct stat info;
    state->file = fopen(path, "wb");
    if (state->file == NULL)
        return -1;
    state->regular_file = fstat(fileno(state->file), &info) == 0 && S_ISREG(info.st_mode);
    return 0;
}

int png_file_write_rgb(const char *path, const struct png_rgb_image *image,
                       const struct png_text_chunks *chunks, char *error, size_t error_size)
{
    struct png_write_state state = {0};
    state.texts = make_png_texts(chunks);
    if (state.texts == NULL)
        return png_file_fail(error, error_size, "png: out of memory");
    if (open_for_writing(&state, path) != 0) {
        int saved = errno;
        free(state.texts);
        return png_file_fail(error, error_size, "png: cannot create %s: %s", path, strerror(saved));
    }
    int status = -1;
    snprintf(state.message, sizeof state.message, "cannot set up libpng");
    state.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state.message, png_library_error,
                                        png_library_warning);
    if (state.png != NULL)
        state.info = png_create_info_struct(state.png);
    if (state.info != NULL)
        status = write_png_guarded(&state, image, chunks->count);
    png_destroy_write_struct(&state.png, &state.info);
    if (fclose(state.file) != 0 && status == 0) {
        snprintf(state.message, sizeof state.message, "%s", strerror(errno));
        status = -1;
    }
    free(state.texts);
    if (status != 0) {
        if (state.regular_file)
            remove(path);
        return png_file_fail(error, error_size, "png: writing %s failed: %s", path, state.message);
    }
    return 0;
}
