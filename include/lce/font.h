/*
 * font.h -- a 5 x 7 pixel bitmap font for the labels the image writers put
 * inside their images (the strain on each movie frame, the legend of the
 * rotation image).  Glyphs: digits, lower-case letters (upper case is drawn
 * as lower case), space and + - . , ' % ( ) = : / _ ; any other character is
 * drawn as a hollow box.  Each glyph advances LCE_FONT_ADVANCE columns
 * (5 of ink, 1 of space) times the scale.
 */
#ifndef LCE_FONT_H
#define LCE_FONT_H

#define LCE_FONT_W 5          /* glyph ink width, pixels at scale 1 */
#define LCE_FONT_ROWS 7       /* glyph height, pixels at scale 1 */
#define LCE_FONT_ADVANCE 6    /* column step per character at scale 1 */

/* Width in pixels of text at scale (>= 1): characters * 6 * scale, less
 * the trailing space column. 0 for an empty string. */
int lce_font_width(const char *text, int scale);

/* Draws text with its top-left corner at column x, row y of an image of
 * w x h pixels with bpp bytes per pixel (1: palette indices, 3: RGB),
 * row-major, top row first.  Each set glyph pixel becomes a scale x scale
 * square of the bpp bytes at colour.  Pixels outside the image are
 * skipped (text may be clipped, never written out of bounds). */
void lce_font_draw(unsigned char *img, int w, int h, int bpp, int x, int y,
                   int scale, const char *text, const unsigned char *colour);

#endif
