/* r2i2 plot tests — reading back the PNG files the plots write. */
#ifndef R2I2_TESTS_PLOT_PNG_CHECK_H
#define R2I2_TESTS_PLOT_PNG_CHECK_H

#include <cairo.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

/* Width and height from the IHDR chunk (bytes 16..23, big-endian); 0 on failure. */
static inline int png_size(const char *path, long *w, long *h)
{
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char b[24];
  *w = *h = 0;
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return 0;
  size_t n = fread(b, 1, sizeof b, fp);
  fclose(fp);
  if (n != sizeof b || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0)
    return 0;
  *w = ((long)b[16] << 24) | ((long)b[17] << 16) | ((long)b[18] << 8) | b[19];
  *h = ((long)b[20] << 24) | ((long)b[21] << 16) | ((long)b[22] << 8) | b[23];
  return 1;
}

/* Pixel (x, y) of an image surface as 8-bit RGB (opaque images only). */
static inline void png_pixel(cairo_surface_t *s, int x, int y, int rgb[3])
{
  const unsigned char *row =
      cairo_image_surface_get_data(s) + (size_t)y * (size_t)cairo_image_surface_get_stride(s);
  uint32_t p;
  memcpy(&p, row + 4 * (size_t)x, 4);
  rgb[0] = (int)((p >> 16) & 0xff);
  rgb[1] = (int)((p >> 8) & 0xff);
  rgb[2] = (int)(p & 0xff);
}

/* Largest channel difference between a pixel and a palette colour. */
static inline int colour_distance(const int rgb[3], const unsigned char want[3])
{
  int d = 0;
  for (int c = 0; c < 3; ++c) {
    int e = rgb[c] - want[c];
    e = e < 0 ? -e : e;
    d = e > d ? e : d;
  }
  return d;
}

#endif
