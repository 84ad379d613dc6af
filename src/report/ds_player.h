/* ds_player: an inline player for a frame sequence, as one self-contained
 * HTML fragment (inline style and script, no external assets; works from
 * file://), for the gallery.
 *
 * The poster (a thumbnail) stands until the reader presses play; then the
 * frames load a few ahead of the one shown (never all at once), and a frame
 * is shown only once it has loaded.  Controls: play/pause, a frame slider,
 * a speed selector (0.1x-4x), the frame counter and time; keys, once the
 * player has focus: space play/pause, left/right one frame, Home/End first
 * and last, up/down speed.  Several players on one page are independent.
 * Without scripts the poster and caption remain.
 *
 * The player's root element carries data-frame (the frame shown, from 1)
 * and data-playing ("1"/"0"), and root.dsPlayer offers play(), pause(),
 * show(i) and frame() to scripts. */
#ifndef DS_PLAYER_H
#define DS_PLAYER_H

#include <stdio.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_player_spec {
    /* relative URL of frame N with one %d or %0Wd, e.g. "frames/ast_50/frame_%05d.png" */
    const char *pattern;
    int first;           /* number of the first frame (drillscope's frames start at 1) */
    int count;           /* frames, >= 1 */
    double fps;          /* frames per second at 1x, > 0 */
    const char *poster;  /* relative URL of the image shown before play; NULL: the first frame */
    const char *caption; /* text under the player; may be NULL */
    int width, height;   /* frame size in pixels, for the layout; 0 when unknown */
    /* the simulated time of the first frame and between frames; with t_step
     * 0 the counter shows the playback time instead */
    double t_start, t_step;
} ds_player_spec;

/* What one page has written so far; zero it for each page. */
typedef struct ds_player_page {
    int players;
} ds_player_page;

/* Writes one player into fp (an HTML body).  The first player of a page
 * also writes the style and script that every player of the page shares.
 * DS_ERR_RANGE (nothing written) for a bad pattern, count or fps. */
int ds_player_write(FILE *fp, ds_player_page *page, const ds_player_spec *spec, ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
