#include "io/map_style.h"

#include <string.h>

const struct map_line_style *map_line_style_named(const char *style)
{
    for (int i = 0; i < map_line_style_count; i++)
        if (strcmp(map_line_styles[i].style, style) == 0)
            return &map_line_styles[i];
    return NULL;
}
