/* ds_scene: meshes, camera, lighting and annotations of the 3-D BHA.
 *
 * Body angle beta places a point at (r cos beta, y, r sin beta); a part
 * rotated by Phi shows body angle beta at world angle beta + Phi (clockwise
 * seen from above, as a drill bit turns).  Every mesh is one interleaved
 * position+normal array; parts share one static buffer and differ by
 * transform and material, so a frame is a dozen uniform updates and draws
 * plus the rock around the bit, rebuilt into its own small buffer.  The
 * rock block never moves: it is drawn with the background, once. */
#include "ds_scene.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_gl.h"
#include "gl_impl.h"
#include "ds_constants.h"

/* Vertical layout [m], nominal state, y up from the bit face.  Lengths along
 * the string are shortened to fit one view; radii are true. */
#define BLADE_TOP 0.10
#define BLADE_WIDTH 0.026
#define BLADE_R0 0.02
#define CROWN_Y0 0.035
#define CROWN_Y1 0.12
#define SHANK_Y0 0.16
#define SHANK_R 0.095
#define SUB_Y0 0.24
#define SUB_Y1 0.38 /* lower BHA top = the lower tool body's shoulder */
#define BHA_R 0.106 /* r_bo */
#define MANDREL_R 0.072
#define MANDREL_TOP 0.74
#define HOUSING_BOT 0.54
#define HOUSING_TOP 1.05
#define HOUSING_IN 0.086
#define WINDOW_Y0 0.60
#define WINDOW_Y1 1.00 /* also the spring seat inside the housing */
#define COLLAR_Y0 1.10
#define COLLAR_Y1 1.26
#define COLLAR_R 0.084
#define COLLAR_BORE 0.036 /* a drill collar's bore: 2 13/16 in through an 8 in collar */
#define BORE_DEPTH 0.08   /* deeper than the camera sees into it */
#define SPRING_R 0.060
#define SPRING_WIRE 0.008
#define SPRING_TURNS 6
#define ROCK_R 0.32
#define ROCK_TOP 0.045
#define ROCK_BOT (-0.16)
/* the camera: its field of view, the heights it frames [m], and the
 * margin [px] the string keeps from the view's top and bottom edges */
#define CAMERA_FOVY (24.0 * DS_PI / 180.0)
#define FRAME_Y_LO (ROCK_BOT - 0.02)
#define FRAME_Y_HI (COLLAR_Y1 + 0.02)
#define FRAME_MARGIN 8.0f
/* drawn travel of the tool: the spline stays visible, the spring positive */
#define TRAVEL_CLOSE 0.14
#define TRAVEL_OPEN 0.12
/* helical spline drawn with the true lead p = 2 pi alpha */
#define SPLINE_STARTS 4.0f

typedef struct material {
    float color[3];
    float specular, shininess;
    int mode;         /* scene.frag PATTERN: the lit program drawing it */
    float pattern[4]; /* scene.frag u_pattern (phase entries set per frame) */
} material;

typedef enum xform {
    XF_WORLD = 0, /* never moves: the background's part */
    XF_BIT,       /* bit angle, bit offset */
    XF_UPPER,     /* BHA angle, upper offset */
    XF_HOUSING,   /* upper offset only: the cut-away stays facing the camera */
    XF_SPRING,    /* upper-body angle, from the lower body's top, scaled to its length */
    XF_COUNT
} xform;

typedef enum part_kind {
    P_PLAIN = 0,
    P_HOUSING, /* stripes follow the BHA angle */
    P_REGIME   /* colour of the current regime */
} part_kind;

typedef struct part {
    int first, count; /* vertices */
    xform xf;
    part_kind kind;
    material mat;
    int closed; /* a closed surface: its back faces never show, so they are culled */
} part;

typedef struct mesh {
    float *v; /* x y z nx ny nz */
    int n, cap;
    int failed;
} mesh;

enum { MAX_PARTS = 32, ROCK_PARTS = 3, PATTERNS = 4 };

/* scene.frag built for one pattern in a pipeline with scene.vert, with
 * their uniforms.  The patterns share the one vertex program, so llvmpipe
 * compiles it once for all of them instead of once a pattern. */
typedef struct lit_program {
    GLuint pipeline, vs, fs;              /* the pipeline is the scene's, the programs gl's */
    GLint u_model, u_normal, u_view_proj; /* of vs */
    GLint u_color, u_spec, u_shine, u_pattern, u_eye; /* of fs */
} lit_program;

typedef struct annot {
    const char *text;
    float ax, ay, az; /* anchor [m] in the part's frame (y before offsets) */
    int upper;        /* 1: moves with the upper body, 0: with the bit, -1: fixed */
    int right;        /* label on the right margin */
} annot;

struct ds_scene {
    ds_scene_setup setup;
    int segs, rim_per_sector;
    lit_program lit[PATTERNS];
    GLuint bg_prog, vao, vbo, rock_vao, rock_vbo, bg_vao, bg_vbo;
    GLint u_bg_top, u_bg_bottom;
    part parts[MAX_PARTS];
    int n_parts, static_vertices;
    float *static_v; /* the parts' vertices (as uploaded), to bound what a frame covers */
    mesh rock;
    int rock_first[ROCK_PARTS], rock_count[ROCK_PARTS];
    size_t rock_bytes;
    double *rim_psi, *rim_y; /* rock rim samples, reused */
    int *rim_in_wedge;
    int cap_rim;
    float view_proj[16];
    float eye[3];
    int vp_w, vp_h;        /* size of the last drawn target [px], which set the camera */
    double wedge0, wedge1; /* cut-away [rad], world angles */
};

/* ---- small linear algebra (column-major 4x4) -------------------------- */

static void mat_mul(float *out, const float *a, const float *b) {
    float r[16];
    for (int c = 0; c < 4; c++)
        for (int row = 0; row < 4; row++) {
            float s = 0.0f;
            for (int k = 0; k < 4; k++) s += a[k * 4 + row] * b[c * 4 + k];
            r[c * 4 + row] = s;
        }
    memcpy(out, r, sizeof r);
}

static void perspective(float *m, double fovy, double aspect, double znear, double zfar) {
    double f = 1.0 / tan(0.5 * fovy);
    memset(m, 0, 16 * sizeof *m);
    m[0] = (float)(f / aspect);
    m[5] = (float)f;
    m[10] = (float)((zfar + znear) / (znear - zfar));
    m[11] = -1.0f;
    m[14] = (float)(2.0 * zfar * znear / (znear - zfar));
}

static void look_at(float *m, const double *eye, const double *at) {
    double f[3] = {at[0] - eye[0], at[1] - eye[1], at[2] - eye[2]};
    double fl = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    for (int i = 0; i < 3; i++) f[i] /= fl;
    /* side = f x up(0,1,0) */
    double s[3] = {-f[2], 0.0, f[0]};
    double sl = sqrt(s[0] * s[0] + s[2] * s[2]);
    s[0] /= sl;
    s[2] /= sl;
    double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    memset(m, 0, 16 * sizeof *m);
    for (int i = 0; i < 3; i++) {
        m[i * 4 + 0] = (float)s[i];
        m[i * 4 + 1] = (float)u[i];
        m[i * 4 + 2] = (float)-f[i];
    }
    m[12] = (float)-(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
    m[13] = (float)-(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    m[14] = (float)(f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2]);
    m[15] = 1.0f;
}

/* Model = translate(0, ty, 0) * rotate_y(phi) * scale(1, sy, 1), and its
 * normal matrix (inverse transpose of the 3x3). */
static void model_matrix(double phi, double ty, double sy, float *m, float *nm) {
    float c = (float)cos(phi), s = (float)sin(phi);
    memset(m, 0, 16 * sizeof *m);
    m[0] = c;
    m[2] = s;
    m[5] = (float)sy;
    m[8] = -s;
    m[10] = c;
    m[13] = (float)ty;
    m[15] = 1.0f;
    memset(nm, 0, 9 * sizeof *nm);
    nm[0] = c;
    nm[2] = s;
    nm[4] = (float)(1.0 / sy);
    nm[6] = -s;
    nm[8] = c;
}

/* ---- mesh building ---------------------------------------------------- */

static void mesh_vertex(mesh *m, const double *p, const double *n) {
    if (m->failed) return;
    if (m->n == m->cap) {
        int cap = m->cap ? 2 * m->cap : 1024;
        float *v = realloc(m->v, (size_t)cap * 6 * sizeof *v);
        if (!v) {
            m->failed = 1;
            return;
        }
        m->v = v;
        m->cap = cap;
    }
    float *d = m->v + (size_t)m->n * 6;
    for (int i = 0; i < 3; i++) {
        d[i] = (float)p[i];
        d[3 + i] = (float)n[i];
    }
    m->n++;
}

/* A triangle wound counter-clockwise as seen from the side its normals
 * point to (the shader darkens back faces, i.e. insides). */
static void mesh_tri(mesh *m, const double *a, const double *b, const double *c, const double *na,
                     const double *nb, const double *nc) {
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double g[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    double s[3] = {na[0] + nb[0] + nc[0], na[1] + nb[1] + nc[1], na[2] + nb[2] + nc[2]};
    mesh_vertex(m, a, na);
    if (g[0] * s[0] + g[1] * s[1] + g[2] * s[2] >= 0.0) {
        mesh_vertex(m, b, nb);
        mesh_vertex(m, c, nc);
    } else {
        mesh_vertex(m, c, nc);
        mesh_vertex(m, b, nb);
    }
}

static void mesh_quad(mesh *m, const double *a, const double *b, const double *c, const double *d,
                      const double *na, const double *nb, const double *nc, const double *nd) {
    mesh_tri(m, a, b, c, na, nb, nc);
    mesh_tri(m, a, c, d, na, nc, nd);
}

/* Flat quad: one normal for all corners, from the geometry, flipped to
 * point towards `toward` (a direction). */
static void mesh_flat_quad(mesh *m, const double *a, const double *b, const double *c,
                           const double *d, const double *toward) {
    double e1[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double e2[3] = {d[0] - b[0], d[1] - b[1], d[2] - b[2]};
    double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(l > 1e-15)) return; /* degenerate: nothing to see */
    double sgn = n[0] * toward[0] + n[1] * toward[1] + n[2] * toward[2] < 0.0 ? -1.0 : 1.0;
    for (int i = 0; i < 3; i++) n[i] *= sgn / l;
    mesh_quad(m, a, b, c, d, n, n, n, n);
}

static void polar(double r, double beta, double y, double *p) {
    p[0] = r * cos(beta);
    p[1] = y;
    p[2] = r * sin(beta);
}

/* Cylinder side r over [y0, y1] and body angles [a0, a1]; normals out
 * (dir = 1) or in (dir = -1). */
static void add_cylinder(mesh *m, double r, double y0, double y1, double a0, double a1, int segs,
                         double dir) {
    for (int i = 0; i < segs; i++) {
        double b0 = a0 + (a1 - a0) * i / segs, b1 = a0 + (a1 - a0) * (i + 1) / segs;
        double p[4][3], n0[3] = {dir * cos(b0), 0, dir * sin(b0)},
                        n1[3] = {dir * cos(b1), 0, dir * sin(b1)};
        polar(r, b0, y0, p[0]);
        polar(r, b1, y0, p[1]);
        polar(r, b1, y1, p[2]);
        polar(r, b0, y1, p[3]);
        mesh_quad(m, p[0], p[1], p[2], p[3], n0, n1, n1, n0);
    }
}

/* Cone frustum from (r0, y0) to (r1, y1), normals outwards. */
static void add_frustum(mesh *m, double r0, double y0, double r1, double y1, int segs) {
    double dr = r1 - r0, dy = y1 - y0, l = sqrt(dr * dr + dy * dy);
    double nr = dy / l, ny = -dr / l;
    for (int i = 0; i < segs; i++) {
        double b0 = DS_TWO_PI * i / segs, b1 = DS_TWO_PI * (i + 1) / segs;
        double p[4][3], n0[3] = {nr * cos(b0), ny, nr * sin(b0)},
                        n1[3] = {nr * cos(b1), ny, nr * sin(b1)};
        polar(r0, b0, y0, p[0]);
        polar(r0, b1, y0, p[1]);
        polar(r1, b1, y1, p[2]);
        polar(r1, b0, y1, p[3]);
        mesh_quad(m, p[0], p[1], p[2], p[3], n0, n1, n1, n0);
    }
}

/* Horizontal annulus r0..r1 at y over [a0, a1], normal +y (up = 1) or -y. */
static void add_annulus(mesh *m, double r0, double r1, double y, double a0, double a1, int segs,
                        double up) {
    double n[3] = {0, up, 0};
    for (int i = 0; i < segs; i++) {
        double b0 = a0 + (a1 - a0) * i / segs, b1 = a0 + (a1 - a0) * (i + 1) / segs;
        double p[4][3];
        polar(r0, b0, y, p[0]);
        polar(r1, b0, y, p[1]);
        polar(r1, b1, y, p[2]);
        polar(r0, b1, y, p[3]);
        mesh_quad(m, p[0], p[1], p[2], p[3], n, n, n, n);
    }
}

/* The flat face in the half-plane at angle b between radii r0 and r1 and
 * heights y0 and y1, facing towards larger angles (dir = 1) or smaller
 * (dir = -1): the side of a cut. */
static void add_radial_face(mesh *m, double r0, double r1, double b, double y0, double y1,
                            double dir) {
    const double toward[3] = {-sin(b) * dir, 0, cos(b) * dir};
    double p[4][3];
    polar(r0, b, y0, p[0]);
    polar(r1, b, y0, p[1]);
    polar(r1, b, y1, p[2]);
    polar(r0, b, y1, p[3]);
    mesh_flat_quad(m, p[0], p[1], p[2], p[3], toward);
}

/* Box spanned by origin o and edge vectors e0, e1, e2 (all six faces). */
static void add_box(mesh *m, const double *o, const double *e0, const double *e1,
                    const double *e2) {
    const double *e[3] = {e0, e1, e2};
    double centre[3];
    for (int i = 0; i < 3; i++) centre[i] = o[i] + 0.5 * (e0[i] + e1[i] + e2[i]);
    for (int axis = 0; axis < 3; axis++)
        for (int side = 0; side < 2; side++) {
            const double *u = e[(axis + 1) % 3], *v = e[(axis + 2) % 3];
            double p[4][3], out[3];
            for (int i = 0; i < 3; i++) {
                double base = o[i] + side * e[axis][i];
                p[0][i] = base;
                p[1][i] = base + u[i];
                p[2][i] = base + u[i] + v[i];
                p[3][i] = base + v[i];
                out[i] = base + 0.5 * (u[i] + v[i]) - centre[i];
            }
            mesh_flat_quad(m, p[0], p[1], p[2], p[3], out);
        }
}

/* Cylinder of radius r from centre c along unit axis w for length len, with
 * end discs; side and caps can go to different meshes (caps = the PDC
 * diamond table at the far end). */
static void add_cutter(mesh *side, mesh *face, const double *c, const double *w, double r,
                       double len, int segs) {
    /* u, v: an orthonormal pair perpendicular to w */
    double u[3] = {0, 1, 0};
    double v[3] = {w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]};
    double vl = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++) v[i] /= vl;
    double fc[3] = {c[0] + len * w[0], c[1] + len * w[1], c[2] + len * w[2]};
    for (int k = 0; k < segs; k++) {
        double t0 = DS_TWO_PI * k / segs, t1 = DS_TWO_PI * (k + 1) / segs;
        double n0[3], n1[3], p[4][3];
        for (int i = 0; i < 3; i++) {
            n0[i] = cos(t0) * u[i] + sin(t0) * v[i];
            n1[i] = cos(t1) * u[i] + sin(t1) * v[i];
            p[0][i] = c[i] + r * n0[i];
            p[1][i] = c[i] + r * n1[i];
            p[2][i] = fc[i] + r * n1[i];
            p[3][i] = fc[i] + r * n0[i];
        }
        mesh_quad(side, p[0], p[1], p[2], p[3], n0, n1, n1, n0);
        mesh_tri(face, fc, p[3], p[2], w, w, w);
    }
}

/* A point of a coil spring's wire, at s turns along its centre line (coil
 * radius R, `turns` turns from y = rw to y = length - rw, so the wire sits
 * on its seats) and angle t around the wire. */
typedef struct wire_point {
    double centre[3], tangent[3]; /* the centre line there, its unit direction */
    double p[3], n[3];            /* the point on the wire's surface, its normal */
} wire_point;

static wire_point spring_point(double R, double length, double rw, int turns, double s, double t) {
    wire_point w;
    const double b = DS_TWO_PI * s, pitch = length / turns;
    w.centre[0] = R * cos(b);
    w.centre[1] = rw + (length - 2 * rw) * s / turns;
    w.centre[2] = R * sin(b);
    double *tg = w.tangent;
    tg[0] = -R * sin(b) * DS_TWO_PI;
    tg[1] = pitch;
    tg[2] = R * cos(b) * DS_TWO_PI;
    const double tl = sqrt(tg[0] * tg[0] + tg[1] * tg[1] + tg[2] * tg[2]);
    for (int k = 0; k < 3; k++) tg[k] /= tl;
    const double nr[3] = {cos(b), 0, sin(b)};
    const double bn[3] = {tg[1] * nr[2] - tg[2] * nr[1], tg[2] * nr[0] - tg[0] * nr[2],
                          tg[0] * nr[1] - tg[1] * nr[0]};
    for (int a = 0; a < 3; a++) {
        w.n[a] = cos(t) * nr[a] + sin(t) * bn[a];
        w.p[a] = w.centre[a] + rw * w.n[a];
    }
    return w;
}

/* Coil spring of `turns` turns, coil radius R, wire radius rw, from y = 0 to
 * y = length (the draw call scales it to the current length); the wire's
 * ends are capped, so it is a closed solid. */
static void add_spring(mesh *m, double R, double rw, double length, int turns, int per_turn,
                       int sides) {
    const int n = turns * per_turn;
    for (int i = 0; i < n; i++) {
        const double s0 = (double)i / per_turn, s1 = (double)(i + 1) / per_turn;
        for (int k = 0; k < sides; k++) {
            const double t0 = DS_TWO_PI * k / sides, t1 = DS_TWO_PI * (k + 1) / sides;
            const wire_point q[4] = {spring_point(R, length, rw, turns, s0, t0),
                                     spring_point(R, length, rw, turns, s1, t0),
                                     spring_point(R, length, rw, turns, s1, t1),
                                     spring_point(R, length, rw, turns, s0, t1)};
            mesh_quad(m, q[0].p, q[1].p, q[2].p, q[3].p, q[0].n, q[1].n, q[2].n, q[3].n);
        }
    }
    /* the two ends: fans facing back along the wire and on along it */
    for (int e = 0; e < 2; e++) {
        const double s_end = e ? (double)turns : 0.0;
        for (int k = 0; k < sides; k++) {
            const wire_point q0 = spring_point(R, length, rw, turns, s_end, DS_TWO_PI * k / sides);
            const wire_point q1 =
                spring_point(R, length, rw, turns, s_end, DS_TWO_PI * (k + 1) / sides);
            double out[3];
            for (int a = 0; a < 3; a++) out[a] = e ? q0.tangent[a] : -q0.tangent[a];
            mesh_tri(m, q0.centre, q0.p, q1.p, out, out, out);
        }
    }
}

/* ---- building the static scene --------------------------------------- */

static material mat(unsigned int rgb, float spec, float shine, int mode) {
    material m = {{(float)((rgb >> 16) & 0xffu) / 255.0f, (float)((rgb >> 8) & 0xffu) / 255.0f,
                   (float)(rgb & 0xffu) / 255.0f},
                  spec,
                  shine,
                  mode,
                  {0, 0, 0, 0}};
    return m;
}

/* Closes the vertices added since *mark into a part. */
static void end_part(ds_scene *s, const mesh *m, int *mark, xform xf, part_kind kind, material mt) {
    if (m->n > *mark && s->n_parts < MAX_PARTS) {
        part *p = &s->parts[s->n_parts++];
        p->first = *mark;
        p->count = m->n - *mark;
        p->xf = xf;
        p->kind = kind;
        p->mat = mt;
        p->closed = 0;
    }
    *mark = m->n;
}

/* The part just ended is closed (every open end hidden inside another
 * part): at 4x MSAA on llvmpipe a back face costs nearly what a front face
 * does even when the depth test rejects it, and a closed part's back faces
 * only ever win a depth tie with a front face exactly on its silhouette
 * (one sample in a few frames). */
static void closed_part(ds_scene *s) {
    if (s->n_parts > 0) s->parts[s->n_parts - 1].closed = 1;
}

static const unsigned int DARK_STEEL = 0x5d6b78, BIT_BODY = 0x5f7389, BLADE = 0x8297ad;
static const unsigned int HOUSING = 0xd9822b, SPRING = 0x2a9d5c, MANDREL = 0xc3ccd4;

static void build_bit(ds_scene *s, mesh *m, int *mark) {
    int segs = s->segs, n = s->setup.blades;
    double a = s->setup.bit_radius;
    double crown = 0.88 * a;
    add_cylinder(m, crown, CROWN_Y0, CROWN_Y1, 0, DS_TWO_PI, segs, 1);
    add_annulus(m, 0, crown, CROWN_Y0, 0, DS_TWO_PI, segs, -1);
    add_frustum(m, crown, CROWN_Y1, SHANK_R, SHANK_Y0, segs);
    add_cylinder(m, SHANK_R, SHANK_Y0, SUB_Y0, 0, DS_TWO_PI, segs, 1);
    end_part(s, m, mark, XF_BIT, P_PLAIN, mat(BIT_BODY, 0.35f, 24.0f, 0));
    closed_part(s);
    for (int j = 0; j < n; j++) {
        double b = DS_TWO_PI * j / n;
        double er[3] = {cos(b), 0, sin(b)}, et[3] = {-sin(b), 0, cos(b)};
        double len = a - BLADE_R0;
        double o[3], e0[3], e1[3], e2[3] = {0, BLADE_TOP, 0};
        for (int i = 0; i < 3; i++) {
            o[i] = BLADE_R0 * er[i] - 0.5 * BLADE_WIDTH * et[i];
            e0[i] = len * er[i];
            e1[i] = BLADE_WIDTH * et[i];
        }
        add_box(m, o, e0, e1, e2);
    }
    end_part(s, m, mark, XF_BIT, P_PLAIN, mat(BLADE, 0.35f, 24.0f, 0));
    closed_part(s);
    /* a band on the crown in the colour of the regime */
    add_cylinder(m, crown + 0.002, CROWN_Y1 - 0.03, CROWN_Y1 - 0.012, 0, DS_TWO_PI, segs, 1);
    end_part(s, m, mark, XF_BIT, P_REGIME, mat(0x2ca02c, 0.2f, 16.0f, 0));
}

/* PDC cutters on each blade's leading face; the diamond tables face the
 * direction of rotation.  Two meshes appended in sequence: sides, tables. */
static void build_cutters(ds_scene *s, mesh *m, int *mark) {
    int n = s->setup.blades;
    double a = s->setup.bit_radius;
    const double rc = 0.0105, len = 0.014;
    int per_blade = (int)floor((a - BLADE_R0 - 0.012) / (2.4 * rc));
    if (per_blade < 2) per_blade = 2;
    int csegs = s->segs >= 40 ? 8 : 6;
    mesh faces = {0};
    for (int j = 0; j < n; j++) {
        double b = DS_TWO_PI * j / n;
        double er[3] = {cos(b), 0, sin(b)}, et[3] = {-sin(b), 0, cos(b)};
        for (int k = 0; k < per_blade; k++) {
            double r = a - rc - 0.002 - k * (a - BLADE_R0 - 2 * rc) / (per_blade - 1) * 0.95;
            double c[3];
            for (int i = 0; i < 3; i++) c[i] = r * er[i] + (0.5 * BLADE_WIDTH - 0.004) * et[i];
            c[1] = rc + 0.001;
            add_cutter(m, &faces, c, et, rc, len, csegs);
        }
    }
    end_part(s, m, mark, XF_BIT, P_PLAIN, mat(0x30353d, 0.3f, 20.0f, 0));
    closed_part(s);
    for (int i = 0; i < faces.n && !faces.failed; i++) {
        double p[3], nn[3];
        for (int k = 0; k < 3; k++) {
            p[k] = (double)faces.v[6 * i + k];
            nn[k] = (double)faces.v[6 * i + 3 + k];
        }
        mesh_vertex(m, p, nn);
    }
    if (faces.failed) m->failed = 1;
    free(faces.v);
    end_part(s, m, mark, XF_BIT, P_PLAIN, mat(0xe4e9f0, 0.9f, 64.0f, 0));
    closed_part(s);
}

/* The collar's top face around its bore, ending the part in progress (the
 * collar), then the bore as a dark part of its own under transform xf: the
 * collar is a closed solid, drawn with its back faces culled. */
static void end_collar(ds_scene *s, mesh *m, int *mark, xform xf, material collar) {
    const int segs = s->segs;
    add_annulus(m, COLLAR_BORE, COLLAR_R, COLLAR_Y1, 0, DS_TWO_PI, segs, 1);
    end_part(s, m, mark, xf, P_PLAIN, collar);
    closed_part(s);
    add_cylinder(m, COLLAR_BORE, COLLAR_Y1 - BORE_DEPTH, COLLAR_Y1, 0, DS_TWO_PI, segs, -1);
    add_annulus(m, 0, COLLAR_BORE, COLLAR_Y1 - BORE_DEPTH, 0, DS_TWO_PI, segs, 1);
    end_part(s, m, mark, xf, P_PLAIN, mat(0x262b31, 0.1f, 12.0f, 0));
    closed_part(s);
}

static void build_string(ds_scene *s, mesh *m, int *mark) {
    int segs = s->segs;
    material collar = mat(DARK_STEEL, 0.45f, 28.0f, 3);
    collar.pattern[0] = 3.0f; /* stripes: the angle shows */
    if (s->setup.model == DS_MODEL_BENCHMARK) {
        /* no tool: one BHA from the bit up to the collar, turning with the bit */
        add_cylinder(m, BHA_R, SUB_Y0, HOUSING_TOP, 0, DS_TWO_PI, segs, 1);
        add_annulus(m, SHANK_R, BHA_R, SUB_Y0, 0, DS_TWO_PI, segs, -1);
        add_frustum(m, BHA_R, HOUSING_TOP, COLLAR_R, COLLAR_Y0, segs);
        add_cylinder(m, COLLAR_R, COLLAR_Y0, COLLAR_Y1, 0, DS_TWO_PI, segs, 1);
        end_collar(s, m, mark, XF_BIT, collar);
        return;
    }
    /* lower BHA (below the tool) */
    add_cylinder(m, BHA_R, SUB_Y0, SUB_Y1, 0, DS_TWO_PI, segs, 1);
    add_annulus(m, SHANK_R, BHA_R, SUB_Y0, 0, DS_TWO_PI, segs, -1);
    add_annulus(m, MANDREL_R, BHA_R, SUB_Y1, 0, DS_TWO_PI, segs, 1);
    end_part(s, m, mark, XF_BIT, P_PLAIN, collar);
    closed_part(s);
    /* lower tool body: the mandrel with the helical spline */
    add_cylinder(m, MANDREL_R, SUB_Y1, MANDREL_TOP, 0, DS_TWO_PI, segs, 1);
    add_annulus(m, 0, MANDREL_R, MANDREL_TOP, 0, DS_TWO_PI, segs, 1);
    material spline = mat(MANDREL, 0.8f, 48.0f, 1);
    spline.pattern[0] = (float)s->setup.helix_lead;
    spline.pattern[1] = SPLINE_STARTS;
    end_part(s, m, mark, XF_BIT, P_PLAIN, spline);
    closed_part(s);
    /* upper tool body: the housing, cut away in front over the window.  A
     * closed solid (the wall between its two radii, solid above the
     * window): every surface meets its neighbours at the same vertices,
     * the window's arc [w0, w1] and the rest split alike at every height,
     * so no crack shows what culling leaves out behind it. */
    double w0 = s->wedge0 + 0.08, w1 = s->wedge1 - 0.08; /* narrower than the rock's */
    double rest0 = w1, rest1 = w0 + DS_TWO_PI;
    int window_segs = (int)ceil(segs * (w1 - w0) / DS_TWO_PI);
    int part_segs = (int)ceil(segs * (rest1 - rest0) / DS_TWO_PI);
    for (int k = 0; k < 2; k++) { /* k = 0: the window's arc, 1: the rest */
        double a0 = k ? rest0 : w0, a1 = k ? rest1 : w1;
        int n = k ? part_segs : window_segs;
        add_cylinder(m, BHA_R, HOUSING_BOT, WINDOW_Y0, a0, a1, n, 1);
        add_cylinder(m, BHA_R, WINDOW_Y1, HOUSING_TOP, a0, a1, n, 1);
        add_cylinder(m, HOUSING_IN, HOUSING_BOT, WINDOW_Y0, a0, a1, n, -1);
        add_annulus(m, HOUSING_IN, BHA_R, HOUSING_BOT, a0, a1, n, -1);
        add_annulus(m, 0, HOUSING_IN, WINDOW_Y1, a0, a1, n, -1); /* the window's ceiling */
        /* under the collar's frustum, which turns: what a seam between the
         * two lets through */
        add_annulus(m, 0, BHA_R, HOUSING_TOP, a0, a1, n, 1);
    }
    /* the wall beside the window, the window's rims */
    add_cylinder(m, BHA_R, WINDOW_Y0, WINDOW_Y1, rest0, rest1, part_segs, 1);
    add_cylinder(m, HOUSING_IN, WINDOW_Y0, WINDOW_Y1, rest0, rest1, part_segs, -1);
    add_annulus(m, HOUSING_IN, BHA_R, WINDOW_Y0, w0, w1, window_segs, 1);
    add_annulus(m, HOUSING_IN, BHA_R, WINDOW_Y1, w0, w1, window_segs, -1);
    add_radial_face(m, HOUSING_IN, BHA_R, w0, WINDOW_Y0, WINDOW_Y1, 1); /* the window's sides */
    add_radial_face(m, HOUSING_IN, BHA_R, w1, WINDOW_Y0, WINDOW_Y1, -1);
    material housing = mat(HOUSING, 0.5f, 32.0f, 3);
    housing.pattern[0] = 3.0f;
    end_part(s, m, mark, XF_HOUSING, P_HOUSING, housing);
    closed_part(s);
    /* collar above the tool */
    add_frustum(m, BHA_R, HOUSING_TOP, COLLAR_R, COLLAR_Y0, segs);
    add_cylinder(m, COLLAR_R, COLLAR_Y0, COLLAR_Y1, 0, DS_TWO_PI, segs, 1);
    end_collar(s, m, mark, XF_UPPER, collar);
    /* the spring between the lower body's top and the seat in the housing */
    add_spring(m, SPRING_R, SPRING_WIRE, WINDOW_Y1 - MANDREL_TOP, SPRING_TURNS,
               s->segs >= 40 ? 12 : 10, 5);
    end_part(s, m, mark, XF_SPRING, P_PLAIN, mat(SPRING, 0.6f, 40.0f, 0));
    closed_part(s);
}

/* ---- rock ------------------------------------------------------------- */

/* Rock part k: 0 the bottomhole, 1 walls and block, 2 cut faces. */
static material rock_material(int k) {
    static const unsigned int rgb[ROCK_PARTS] = {0xdcc39a, 0xc2a276, 0xa98658};
    material m = mat(rgb[k], 0.08f, 12.0f, k == 0 ? 0 : 2);
    m.pattern[0] = 0.045f; /* strata spacing [m] */
    return m;
}

/* The block around the hole, outside the cut-away wedge: its side, its top
 * and the floor of the notch (the walls' material), then the outer parts
 * of the two cut faces.  None depends on the state. */
static void build_rock_block(ds_scene *s, mesh *m, int *mark) {
    const double a = s->setup.bit_radius, w0 = s->wedge0, w1 = s->wedge1;
    const int segs = s->segs;
    const int outer = (int)ceil(segs * (DS_TWO_PI - (w1 - w0)) / DS_TWO_PI);
    for (int i = 0; i < outer; i++) { /* the side in flat facets, as a block is cut */
        double b0 = w1 + (w0 + DS_TWO_PI - w1) * i / outer,
               b1 = w1 + (w0 + DS_TWO_PI - w1) * (i + 1) / outer, p[4][3];
        double bm = 0.5 * (b0 + b1), out[3] = {cos(bm), 0, sin(bm)};
        polar(ROCK_R, b0, ROCK_BOT, p[0]);
        polar(ROCK_R, b1, ROCK_BOT, p[1]);
        polar(ROCK_R, b1, ROCK_TOP, p[2]);
        polar(ROCK_R, b0, ROCK_TOP, p[3]);
        mesh_flat_quad(m, p[0], p[1], p[2], p[3], out);
    }
    add_annulus(m, a, ROCK_R, ROCK_TOP, w1, w0 + DS_TWO_PI, outer, 1);
    add_annulus(m, a, ROCK_R, ROCK_BOT, w0, w1, (int)ceil(segs * (w1 - w0) / DS_TWO_PI), 1);
    end_part(s, m, mark, XF_WORLD, P_PLAIN, rock_material(1));
    add_radial_face(m, a, ROCK_R, w0, ROCK_BOT, ROCK_TOP, 1);
    add_radial_face(m, a, ROCK_R, w1, ROCK_BOT, ROCK_TOP, -1);
    end_part(s, m, mark, XF_WORLD, P_PLAIN, rock_material(2));
}

/* Profile value (rock depth relative to the bit, m) a rotation lam after the
 * last blade passed, lam in [0, 2 pi/n]. */
static double profile_at(const ds_scene_state *st, double lam, double sector) {
    if (!st->profile || st->n_profile < 2) return 0.0;
    double f = (1.0 - lam / sector) * (st->n_profile - 1);
    if (f <= 0) return st->profile[0];
    if (f >= st->n_profile - 1) return st->profile[st->n_profile - 1];
    int i = (int)f;
    double w = f - i;
    return st->profile[i] * (1 - w) + st->profile[i + 1] * w;
}

static int rim_push(ds_scene *s, int *n, double psi, double y) {
    if (*n == s->cap_rim) {
        int cap = s->cap_rim ? 2 * s->cap_rim : 256;
        double *a = realloc(s->rim_psi, (size_t)cap * sizeof *a);
        if (!a) return 0;
        s->rim_psi = a;
        double *b = realloc(s->rim_y, (size_t)cap * sizeof *b);
        if (!b) return 0;
        s->rim_y = b;
        int *c = realloc(s->rim_in_wedge, (size_t)cap * sizeof *c);
        if (!c) return 0;
        s->rim_in_wedge = c;
        s->cap_rim = cap;
    }
    s->rim_psi[*n] = psi;
    s->rim_y[*n] = y;
    s->rim_in_wedge[*n] = 0;
    (*n)++;
    return 1;
}

static int cmp_angle(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Surface height (scene y) at world angle psi; at a blade, side -1 is just
 * behind it (freshly cut, low) and +1 just ahead (the step d_n higher). */
static double surface_y(const ds_scene *s, const ds_scene_state *st, double base, double psi,
                        int side) {
    double sector = DS_TWO_PI / s->setup.blades;
    double lam = fmod(st->bit_angle - psi, sector);
    if (lam < 0) lam += sector;
    if (side > 0 && lam < 1e-9) lam = sector;
    if (side < 0 && lam > sector - 1e-9) lam = 0;
    return base - s->setup.axial_exaggeration * profile_at(st, lam, sector);
}

/* Rebuilds the rock that the bit's state shapes: the bottomhole surface
 * with its steps, the borehole wall, the core's side in the wedge and the
 * inner parts of the cut faces (the block is build_rock_block's). */
static int build_rock(ds_scene *s, const ds_scene_state *st, double base) {
    mesh *m = &s->rock;
    m->n = 0;
    m->failed = 0;
    int n = s->setup.blades;
    double a = s->setup.bit_radius;
    double w0 = s->wedge0, w1 = s->wedge1;
    /* breakpoints in [w0, w0 + 2 pi): the wedge end and every blade */
    double bp[66];
    int nb = 0;
    bp[nb++] = w0;
    bp[nb++] = w1;
    for (int j = 0; j < n; j++) {
        double psi = fmod(st->bit_angle + DS_TWO_PI * j / n - w0, DS_TWO_PI);
        if (psi < 0) psi += DS_TWO_PI;
        if (psi > 1e-9 && fabs(psi - (w1 - w0)) > 1e-9) bp[nb++] = w0 + psi;
    }
    qsort(bp, (size_t)nb, sizeof bp[0], cmp_angle);
    double step = DS_TWO_PI / (n * s->rim_per_sector);
    int nr = 0;
    for (int k = 0; k < nb; k++) {
        double p0 = bp[k], p1 = k + 1 < nb ? bp[k + 1] : w0 + DS_TWO_PI;
        if (!rim_push(s, &nr, p0, surface_y(s, st, base, p0, -1))) return 0;
        if (!rim_push(s, &nr, p0, surface_y(s, st, base, p0, +1))) return 0;
        int pieces = (int)ceil((p1 - p0) / step - 1e-9);
        for (int i = 1; i < pieces; i++) {
            double p = p0 + (p1 - p0) * i / pieces;
            if (!rim_push(s, &nr, p, surface_y(s, st, base, p, 0))) return 0;
        }
    }
    if (!rim_push(s, &nr, w0 + DS_TWO_PI, surface_y(s, st, base, w0, -1))) return 0;
    for (int i = 0; i + 1 < nr; i++) {
        double mid = 0.5 * (s->rim_psi[i] + s->rim_psi[i + 1]);
        s->rim_in_wedge[i] = mid < w1;
    }
    const double up[3] = {0, 1, 0};
    /* surface (and the steps, where two samples share an angle) */
    s->rock_first[0] = m->n;
    for (int i = 0; i + 1 < nr; i++) {
        double c0[3] = {0, s->rim_y[i], 0}, c1[3] = {0, s->rim_y[i + 1], 0}, p0[3], p1[3];
        polar(a, s->rim_psi[i], s->rim_y[i], p0);
        polar(a, s->rim_psi[i + 1], s->rim_y[i + 1], p1);
        if (fabs(s->rim_psi[i + 1] - s->rim_psi[i]) < 1e-12) {
            /* a step faces the blade behind it (towards smaller angles) */
            double b = s->rim_psi[i], t[3] = {sin(b), 0, -cos(b)};
            mesh_flat_quad(m, c0, p0, p1, c1, t);
        } else {
            mesh_flat_quad(m, c0, p0, p1, c1, up);
        }
    }
    s->rock_count[0] = m->n - s->rock_first[0];
    /* borehole wall outside the wedge; the core's side inside it */
    s->rock_first[1] = m->n;
    for (int i = 0; i + 1 < nr; i++) {
        double b0 = s->rim_psi[i], b1 = s->rim_psi[i + 1];
        if (b1 - b0 < 1e-12) continue;
        double p[4][3], bm = 0.5 * (b0 + b1);
        int in = s->rim_in_wedge[i];
        double out[3] = {(in ? 1 : -1) * cos(bm), 0, (in ? 1 : -1) * sin(bm)};
        double ylo0 = in ? ROCK_BOT : s->rim_y[i], ylo1 = in ? ROCK_BOT : s->rim_y[i + 1];
        double yhi0 = in ? s->rim_y[i] : ROCK_TOP, yhi1 = in ? s->rim_y[i + 1] : ROCK_TOP;
        polar(a, b0, ylo0, p[0]);
        polar(a, b1, ylo1, p[1]);
        polar(a, b1, yhi1, p[2]);
        polar(a, b0, yhi0, p[3]);
        mesh_flat_quad(m, p[0], p[1], p[2], p[3], out);
    }
    s->rock_count[1] = m->n - s->rock_first[1];
    /* the two cut faces of the wedge, facing into it */
    s->rock_first[2] = m->n;
    double edges[2] = {w0, w1};
    for (int e = 0; e < 2; e++) {
        double b = edges[e], ys = surface_y(s, st, base, b, e ? -1 : 1);
        add_radial_face(m, 0, a, b, ROCK_BOT, ys, e ? -1 : 1);
    }
    s->rock_count[2] = m->n - s->rock_first[2];
    return !m->failed;
}

/* ---- public ----------------------------------------------------------- */

ds_rgba ds_regime_color(ds_regime r) {
    switch (r) {
    case DS_REGIME_DRILLING: return ds_rgb_hex(0x2ca02c, 1);
    case DS_REGIME_AXIAL_STICK: return ds_rgb_hex(0xe6a000, 1);
    case DS_REGIME_LIFT_OFF: return ds_rgb_hex(0x1f77b4, 1);
    case DS_REGIME_TORSIONAL_STICK: return ds_rgb_hex(0xd62728, 1);
    }
    return ds_rgb_hex(0x777777, 1);
}

static double clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

void ds_scene_layout_of(const ds_scene *s, const ds_scene_state *st, ds_scene_layout *out) {
    memset(out, 0, sizeof *out);
    out->bit_offset = -s->setup.axial_exaggeration * st->bit_depth;
    if (s->setup.model == DS_MODEL_BENCHMARK) {
        out->upper_offset = out->bit_offset;
        out->housing_bottom = out->mandrel_shoulder = SUB_Y1 + out->bit_offset;
        return;
    }
    double c = s->setup.tool_exaggeration * st->tool_contraction;
    double cc = clampd(c, -TRAVEL_OPEN, TRAVEL_CLOSE);
    out->clamped = cc != c;
    /* contraction: the upper body slides down over the lower one */
    out->upper_offset = out->bit_offset - cc;
    out->housing_bottom = HOUSING_BOT + out->upper_offset;
    out->mandrel_shoulder = SUB_Y1 + out->bit_offset;
    out->exposed_spline = out->housing_bottom - out->mandrel_shoulder;
    out->spring_length = (WINDOW_Y1 + out->upper_offset) - (MANDREL_TOP + out->bit_offset);
}

int ds_scene_create(ds_gl *gl, const ds_scene_setup *setup, ds_scene **out, ds_error *err) {
    *out = NULL;
    if (!setup || setup->blades < 1 || setup->blades > 64 || !(setup->bit_radius > 0.05) ||
        !(setup->bit_radius < ROCK_R - 0.05) || !(setup->axial_exaggeration > 0) ||
        !(setup->tool_exaggeration > 0) ||
        (setup->model == DS_MODEL_TOOL && !(setup->helix_lead > 0)) || setup->width < 16 ||
        setup->height < 16 || !(setup->text_scale >= 0.0f && setup->text_scale <= 4.0f))
        return ds_error_set(err, DS_ERR_RANGE,
                            "scene: bad setup (blades 1..64, bit radius 0.05..0.33 m, positive "
                            "exaggerations, viewport at least 16x16 px, text scale 0..4)");
    ds_scene *s = calloc(1, sizeof *s);
    if (!s) return ds_error_set(err, DS_ERR_NOMEM, "scene: out of memory");
    s->setup = *setup;
    if (s->setup.text_scale == 0.0f) s->setup.text_scale = 1.0f;
    int lod = setup->height < setup->width ? setup->height : setup->width;
    s->segs = (int)clampd(lod / 12, 20, 56);
    s->rim_per_sector = (int)clampd(2 * s->segs / setup->blades, 4, 32);
    /* camera on the +z side, a little to the left; the cut-away faces it */
    double cam_psi = 0.5 * DS_PI + 0.45;
    s->wedge0 = cam_psi - 1.2;
    s->wedge1 = cam_psi + 1.2;

    int rc = DS_OK;
    for (int k = 0; k < PATTERNS; k++) {
        char defines[32];
        snprintf(defines, sizeof defines, "#define PATTERN %d\n", k);
        lit_program *l = &s->lit[k];
        rc = ds_gl_stage_program(gl, DS_SHADER_VERTEX, "scene.vert", NULL, &l->vs, err);
        if (rc == DS_OK)
            rc = ds_gl_stage_program(gl, DS_SHADER_FRAGMENT, "scene.frag", defines, &l->fs, err);
        if (rc != DS_OK) break;
        glGenProgramPipelines(1, &l->pipeline);
        glUseProgramStages(l->pipeline, GL_VERTEX_SHADER_BIT, l->vs);
        glUseProgramStages(l->pipeline, GL_FRAGMENT_SHADER_BIT, l->fs);
        l->u_model = glGetUniformLocation(l->vs, "u_model");
        l->u_normal = glGetUniformLocation(l->vs, "u_normal_matrix");
        l->u_view_proj = glGetUniformLocation(l->vs, "u_view_proj");
        l->u_color = glGetUniformLocation(l->fs, "u_color");
        l->u_spec = glGetUniformLocation(l->fs, "u_specular");
        l->u_shine = glGetUniformLocation(l->fs, "u_shininess");
        l->u_pattern = glGetUniformLocation(l->fs, "u_pattern");
        l->u_eye = glGetUniformLocation(l->fs, "u_eye");
    }
    if (rc == DS_OK)
        rc = ds_gl_program(gl, "scene_bg.vert", "scene_bg.frag", NULL, &s->bg_prog, err);
    if (rc != DS_OK) {
        ds_scene_free(s);
        return rc;
    }
    s->u_bg_top = glGetUniformLocation(s->bg_prog, "u_top");
    s->u_bg_bottom = glGetUniformLocation(s->bg_prog, "u_bottom");

    mesh m = {0};
    int mark = 0;
    build_bit(s, &m, &mark);
    build_cutters(s, &m, &mark);
    build_string(s, &m, &mark);
    build_rock_block(s, &m, &mark);
    if (m.failed) {
        free(m.v);
        ds_scene_free(s);
        return ds_error_set(err, DS_ERR_NOMEM, "scene: out of memory building meshes");
    }
    s->static_vertices = m.n;

    glGenVertexArrays(1, &s->vao);
    glGenBuffers(1, &s->vbo);
    glBindVertexArray(s->vao);
    glBindBuffer(GL_ARRAY_BUFFER, s->vbo);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)m.n * 6 * sizeof(float)), m.v,
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)(3 * sizeof(float)));
    s->static_v = m.v;

    glGenVertexArrays(1, &s->rock_vao);
    glGenBuffers(1, &s->rock_vbo);
    glBindVertexArray(s->rock_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s->rock_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (void *)(3 * sizeof(float)));

    static const float quad[12] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glGenVertexArrays(1, &s->bg_vao);
    glGenBuffers(1, &s->bg_vbo);
    glBindVertexArray(s->bg_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s->bg_vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), (void *)0);
    glBindVertexArray(0);
    if (glGetError() != GL_NO_ERROR) {
        ds_scene_free(s);
        return ds_error_set(err, DS_ERR_GL, "scene: creating the vertex buffers failed");
    }
    *out = s;
    return DS_OK;
}

void ds_scene_free(ds_scene *s) {
    if (!s) return;
    /* unbound first: a deleted pipeline left current would be bound again
     * by name, an error, at the next glUseProgram(0) */
    glBindProgramPipeline(0);
    for (int k = 0; k < PATTERNS; k++)
        if (s->lit[k].pipeline) glDeleteProgramPipelines(1, &s->lit[k].pipeline);
    if (s->vbo) glDeleteBuffers(1, &s->vbo);
    if (s->rock_vbo) glDeleteBuffers(1, &s->rock_vbo);
    if (s->bg_vbo) glDeleteBuffers(1, &s->bg_vbo);
    if (s->vao) glDeleteVertexArrays(1, &s->vao);
    if (s->rock_vao) glDeleteVertexArrays(1, &s->rock_vao);
    if (s->bg_vao) glDeleteVertexArrays(1, &s->bg_vao);
    free(s->rock.v);
    free(s->static_v);
    free(s->rim_psi);
    free(s->rim_y);
    free(s->rim_in_wedge);
    free(s);
}

/* The view and projection for a camera `dist` from the string's middle. */
static void camera_at(ds_scene *s, double dist, double aspect) {
    const double fovy = CAMERA_FOVY, y_mid = 0.5 * (FRAME_Y_LO + FRAME_Y_HI);
    double el = 24.0 * DS_PI / 180.0, az = 0.5 * DS_PI + 0.45;
    double at[3] = {0, y_mid - 0.02, 0};
    double eye[3] = {dist * cos(el) * cos(az), at[1] + dist * sin(el), dist * cos(el) * sin(az)};
    float v[16], p[16];
    look_at(v, eye, at);
    perspective(p, fovy, aspect, 0.2 * dist, 3.0 * dist);
    mat_mul(s->view_proj, p, v);
    for (int i = 0; i < 3; i++) s->eye[i] = (float)eye[i];
}

/* Whether the collar's top rim (the tool drawn at its full extension) and
 * the rock block's bottom rim project at least FRAME_MARGIN px inside the
 * top and bottom of the view. */
static int fits_vertically(const ds_scene *s) {
    const double top = COLLAR_Y1 + (s->setup.model == DS_MODEL_TOOL ? TRAVEL_OPEN : 0.0);
    const float lo = FRAME_MARGIN, hi = (float)s->vp_h - FRAME_MARGIN;
    for (int k = 0; k < 16; k++) {
        const double psi = DS_TWO_PI * k / 16;
        float px, py;
        if (!ds_scene_project(s, COLLAR_R * cos(psi), top, COLLAR_R * sin(psi), &px, &py) ||
            py < lo)
            return 0;
        if (!ds_scene_project(s, ROCK_R * cos(psi), ROCK_BOT, ROCK_R * sin(psi), &px, &py) ||
            py > hi)
            return 0;
    }
    return 1;
}

/* Camera framing the string from the rock block to the collar: the width
 * fills the middle 62 % (the labels take the margins); where the view is
 * too short for that, the camera backs off until the height fits (a
 * lecture's frame gives the captions a band). */
static void set_camera(ds_scene *s, int w, int h) {
    const double aspect = (double)w / h, t = tan(0.5 * CAMERA_FOVY);
    const double half_h = 0.5 * (FRAME_Y_HI - FRAME_Y_LO), half_w = ROCK_R + 0.03;
    const double need = fmax(half_h / t, half_w / (0.62 * t * aspect));
    double dist = need * 1.06 + ROCK_R;
    camera_at(s, dist, aspect);
    if (fits_vertically(s)) return;
    /* the smallest distance that fits, to a millimetre of the scene */
    double near = dist, far = 2.0 * dist;
    for (int k = 0; k < 8; k++, far *= 2.0) {
        camera_at(s, far, aspect);
        if (fits_vertically(s)) break;
    }
    while (far - near > 1e-3) {
        const double mid = 0.5 * (near + far);
        camera_at(s, mid, aspect);
        if (fits_vertically(s))
            far = mid;
        else
            near = mid;
    }
    camera_at(s, far, aspect);
}

/* Draws vertices [first, first + count) of the bound array in material m
 * with its pattern's program, placed by a model matrix. */
static void draw_lit(const ds_scene *s, const material *m, const float *pattern, const float *model,
                     const float *normal, int first, int count) {
    const lit_program *l = &s->lit[m->mode];
    /* the pipeline first: no program in use (one would override it), and
     * Mesa's glUseProgram(0) binds the current pipeline again by name */
    glBindProgramPipeline(l->pipeline);
    glUseProgram(0);
    glProgramUniformMatrix4fv(l->vs, l->u_model, 1, GL_FALSE, model);
    glProgramUniformMatrix3fv(l->vs, l->u_normal, 1, GL_FALSE, normal);
    glProgramUniform3fv(l->fs, l->u_color, 1, m->color);
    glProgramUniform1f(l->fs, l->u_spec, m->specular);
    glProgramUniform1f(l->fs, l->u_shine, m->shininess);
    glProgramUniform4fv(l->fs, l->u_pattern, 1, pattern);
    glDrawArrays(GL_TRIANGLES, first, count);
}

/* The camera depends on the target's size alone: set when that changes. */
static void fit_camera(ds_scene *s, int w, int h) {
    if (w == s->vp_w && h == s->vp_h) return;
    s->vp_w = w;
    s->vp_h = h;
    set_camera(s, w, h);
}

/* The lit programs with the camera's uniforms, depth test on. */
static void begin_lit(const ds_scene *s, int w, int h) {
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    for (int k = 0; k < PATTERNS; k++) {
        const lit_program *l = &s->lit[k];
        glProgramUniformMatrix4fv(l->vs, l->u_view_proj, 1, GL_FALSE, s->view_proj);
        glProgramUniform3fv(l->fs, l->u_eye, 1, s->eye);
    }
}

/* Draws the parts in the world frame (world = 1: the background's) or the
 * moving ones (world = 0) with the model matrices of their transforms; st
 * gives the housing's phase and the regime's colour (NULL for the world). */
static void draw_parts(const ds_scene *s, const ds_scene_state *st, int world,
                       const float (*model)[16], const float (*normal)[9]) {
    glBindVertexArray(s->vao);
    for (int i = 0; i < s->n_parts; i++) {
        const part *p = &s->parts[i];
        if ((p->xf == XF_WORLD) != world) continue;
        material m = p->mat;
        float pattern[4];
        memcpy(pattern, m.pattern, sizeof pattern);
        if (p->kind == P_HOUSING) pattern[1] = (float)fmod(st->bha_angle, DS_TWO_PI);
        if (p->kind == P_REGIME) {
            const ds_rgba rc = ds_regime_color(st->regime);
            m.color[0] = rc.r;
            m.color[1] = rc.g;
            m.color[2] = rc.b;
        }
        const int cull = p->closed && !s->setup.back_faces;
        if (cull) glEnable(GL_CULL_FACE);
        draw_lit(s, &m, pattern, model[p->xf], normal[p->xf], p->first, p->count);
        if (cull) glDisable(GL_CULL_FACE);
    }
}

void ds_scene_draw_background(ds_scene *s, int w, int h) {
    fit_camera(s, w, h);
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(s->bg_prog);
    glUniform3f(s->u_bg_top, 0.925f, 0.945f, 0.965f);
    glUniform3f(s->u_bg_bottom, 0.80f, 0.835f, 0.87f);
    glBindVertexArray(s->bg_vao);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    /* a whole-target clear of depth and stencil together: llvmpipe's fast
     * one; depth alone keeps the stencil bits of D24S8 and is a read and a
     * write of every sample (the stencil is unused) */
    glClear(GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    begin_lit(s, w, h);
    float model[XF_COUNT][16], normal[XF_COUNT][9];
    model_matrix(0, 0, 1, model[XF_WORLD], normal[XF_WORLD]);
    draw_parts(s, NULL, 1, (const float(*)[16])model, (const float(*)[9])normal);
    glBindVertexArray(0);
    glDisable(GL_DEPTH_TEST);
}

int ds_scene_draw(ds_scene *s, const ds_scene_state *st, int w, int h, ds_error *err) {
    ds_scene_draw_background(s, w, h);
    return ds_scene_draw_objects(s, st, w, h, NULL, err);
}

/* Pixel position (top-left origin) in the last drawn target of a point with
 * clip coordinates (cx, cy, ., cw); 0 if it lies behind the camera. */
static int clip_to_pixels(const ds_scene *s, double cx, double cy, double cw, float *px,
                          float *py) {
    if (!(cw > 1e-9)) return 0;
    *px = (float)((0.5 * cx / cw + 0.5) * s->vp_w);
    *py = (float)((0.5 - 0.5 * cy / cw) * s->vp_h);
    return 1;
}

/* Widens the pixel box b (x0 y0 x1 y1, top-down) over the projections of n
 * interleaved position+normal vertices placed by model matrix m.  0 if one
 * lies behind the camera. */
static int cover_points(const ds_scene *s, const float *m, const float *v, int n, float *b) {
    float pm[16]; /* view_proj * m: clip coordinates of a point of the part */
    mat_mul(pm, s->view_proj, m);
    for (int k = 0; k < n; k++, v += 6) {
        const float cx = pm[0] * v[0] + pm[4] * v[1] + pm[8] * v[2] + pm[12];
        const float cy = pm[1] * v[0] + pm[5] * v[1] + pm[9] * v[2] + pm[13];
        const float cw = pm[3] * v[0] + pm[7] * v[1] + pm[11] * v[2] + pm[15];
        float px, py;
        if (!clip_to_pixels(s, (double)cx, (double)cy, (double)cw, &px, &py)) return 0;
        b[0] = fminf(b[0], px);
        b[1] = fminf(b[1], py);
        b[2] = fmaxf(b[2], px);
        b[3] = fmaxf(b[3], py);
    }
    return 1;
}

/* The pixels the moving parts and the rock around the bit cover in a w x h
 * target: the box of their projected vertices, with a margin of two pixels for the
 * rasteriser's rounding and the multisample positions. */
static ds_gl_rect drawn_rect(const ds_scene *s, const float (*model)[16], int w, int h) {
    float b[4] = {HUGE_VALF, HUGE_VALF, -HUGE_VALF, -HUGE_VALF};
    int ok = 1;
    for (int i = 0; i < s->n_parts && ok; i++) {
        const part *p = &s->parts[i];
        if (p->xf != XF_WORLD)
            ok = cover_points(s, model[p->xf], s->static_v + (size_t)p->first * 6, p->count, b);
    }
    if (ok) ok = cover_points(s, model[XF_WORLD], s->rock.v, s->rock.n, b);
    if (!ok || !(b[0] <= b[2])) return (ds_gl_rect){0, 0, w, h};
    /* clamped to the target: nothing seen may also be nothing drawn */
    const int x0 = (int)clampd(floor((double)b[0]) - 2, 0, w),
              y0 = (int)clampd(floor((double)b[1]) - 2, 0, h);
    const int x1 = (int)clampd(ceil((double)b[2]) + 2, x0, w),
              y1 = (int)clampd(ceil((double)b[3]) + 2, y0, h);
    return (ds_gl_rect){x0, y0, x1 - x0, y1 - y0};
}

int ds_scene_draw_objects(ds_scene *s, const ds_scene_state *st, int w, int h, ds_gl_rect *drawn,
                          ds_error *err) {
    ds_scene_layout L;
    ds_scene_layout_of(s, st, &L);
    fit_camera(s, w, h);
    if (!build_rock(s, st, L.bit_offset))
        return ds_error_set(err, DS_ERR_NOMEM, "scene: out of memory building the rock");

    begin_lit(s, w, h);
    float model[XF_COUNT][16], normal[XF_COUNT][9];
    double spring_scale = L.spring_length / (WINDOW_Y1 - MANDREL_TOP);
    model_matrix(0, 0, 1, model[XF_WORLD], normal[XF_WORLD]);
    model_matrix(st->bit_angle, L.bit_offset, 1, model[XF_BIT], normal[XF_BIT]);
    model_matrix(st->bha_angle, L.upper_offset, 1, model[XF_UPPER], normal[XF_UPPER]);
    model_matrix(0, L.upper_offset, 1, model[XF_HOUSING], normal[XF_HOUSING]);
    model_matrix(st->bha_angle, MANDREL_TOP + L.bit_offset,
                 spring_scale > 0.05 ? spring_scale : 0.05, model[XF_SPRING], normal[XF_SPRING]);
    if (drawn) *drawn = drawn_rect(s, (const float(*)[16])model, w, h);
    draw_parts(s, st, 0, (const float(*)[16])model, (const float(*)[9])normal);

    /* rock: one upload into a buffer that only ever grows */
    size_t bytes = (size_t)s->rock.n * 6 * sizeof(float);
    glBindVertexArray(s->rock_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s->rock_vbo);
    if (bytes > s->rock_bytes) {
        s->rock_bytes = bytes * 3 / 2;
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)s->rock_bytes, NULL, GL_DYNAMIC_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)bytes, s->rock.v);
    for (int k = 0; k < ROCK_PARTS; k++) {
        const material m = rock_material(k);
        draw_lit(s, &m, m.pattern, model[XF_WORLD], normal[XF_WORLD], s->rock_first[k],
                 s->rock_count[k]);
    }
    glBindVertexArray(0);
    glDisable(GL_DEPTH_TEST);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        return ds_error_set(err, DS_ERR_GL, "scene: drawing failed: %s", ds_gl_error_name(e));
    return DS_OK;
}

int ds_scene_project(const ds_scene *s, double x, double y, double z, float *px, float *py) {
    const float *m = s->view_proj;
    double c[4];
    for (int r = 0; r < 4; r++)
        c[r] = (double)m[r] * x + (double)m[4 + r] * y + (double)m[8 + r] * z + (double)m[12 + r];
    return clip_to_pixels(s, c[0], c[1], c[3], px, py);
}

int ds_scene_triangles(const ds_scene *s) { return (s->static_vertices + s->rock.n) / 3; }

/* ---- annotations ------------------------------------------------------ */

/* 1, 2 or 5 times a power of ten, at most v. */
static double nice_below(double v) {
    double p = pow(10.0, floor(log10(v)));
    return v >= 5 * p ? 5 * p : v >= 2 * p ? 2 * p : p;
}

static void format_length(double m, char *buf, size_t size) {
    if (m >= 1e-3)
        snprintf(buf, size, "%g mm", m * 1e3);
    else
        snprintf(buf, size, "%g \\mum", m * 1e6);
}

/* how far below the view's top edge a label's anchor must lie [px] */
#define ANCHOR_CLEAR 3.0f

typedef struct label {
    const char *text;
    double r, psi_off, y; /* anchor: radius, angle from the silhouette, height [m] */
    double slide;         /* how far down its part the anchor may slide [m] */
    int moves;            /* 0 fixed, 1 with the bit, 2 with the upper body */
    int right;
} label;

/* Where a label's leader ends on its part, the point (x, y, z): when that
 * projects above the label's row `want` (the string drawn high, the bit's
 * motion exaggerated), the anchor slides down the part, at most `slide`,
 * to where the part shows at or below the row; if all of that stays above
 * the row, to the slide's end.  0 when the point lies behind the camera. */
static int anchor_point(const ds_scene *s, double x, double z, double y, double slide, float want,
                        float *px, float *py) {
    if (!ds_scene_project(s, x, y, z, px, py)) return 0;
    if (*py >= want || !(slide > 0.0)) return 1;
    double lo = y - slide, hi = y; /* lo projects at or below the row, hi above */
    if (!ds_scene_project(s, x, lo, z, px, py)) return 0;
    if (*py < want) return 1;
    for (int k = 0; k < 30; k++) {
        const double mid = 0.5 * (lo + hi);
        float mx, my;
        if (ds_scene_project(s, x, mid, z, &mx, &my) && my >= want)
            lo = mid;
        else
            hi = mid;
    }
    return ds_scene_project(s, x, lo, z, px, py);
}

/* The light box (x, y, width, height) behind a label w px wide of font
 * size fs at (x, y), its text left of x when `right`: readable over the
 * parts and the rock. */
static void backing_box(float x, float y, float w, float fs, int right, float *box) {
    box[0] = right ? x - w - 3 : x - 3;
    box[1] = y - 0.62f * fs;
    box[2] = w + 6;
    box[3] = 1.24f * fs;
}

static void fill_backing(ds_canvas *c, const float *box) {
    ds_canvas_fill_rect(c, box[0], box[1], box[2], box[3], ds_rgb_hex(0xf4f7fa, 0.8f));
}

/* A vertical scale bar of `len_px` pixels at (x, y_bottom), with a label. */
static void scale_bar(ds_canvas *c, float x, float yb, float len_px, const char *text, float fs,
                      ds_rgba ink) {
    ds_line_style ls = ds_line_solid(2.0f, ink);
    ds_canvas_line(c, x, yb, x, yb - len_px, &ls);
    ds_canvas_line(c, x - 4, yb, x + 4, yb, &ls);
    ds_canvas_line(c, x - 4, yb - len_px, x + 4, yb - len_px, &ls);
    ds_text_style ts = {fs, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f};
    float box[4];
    backing_box(x + 9, yb - 0.5f * len_px, ds_font_measure(text, fs).width, fs, 0, box);
    fill_backing(c, box);
    ds_canvas_text(c, text, x + 9, yb - 0.5f * len_px, &ts, ink);
}

/* The labels' text size [px] in the last drawn target. */
static float label_size(const ds_scene *s) {
    return (float)clampd((double)s->vp_h / 44.0, 11.0, 24.0) * s->setup.text_scale;
}

/* The regime badge, top left: BADGE px in, its text bfs high. */
static const float BADGE = 8;
static float badge_height(float fs) { return 1.7f * (fs * 1.15f); }

/* The scale bars, bottom left: pixels per scene metre at the axis, at the
 * bit's level (0 if that cannot be projected), and the bars' lengths. */
typedef struct bars {
    float x, yb, tool_yb;    /* the feet of the lower (axial) and upper (tool) bars */
    float axial_px, tool_px; /* lengths; tool_px 0 without the tool */
    double axial_m, tool_m;  /* the lengths they stand for [m] */
    float fs;                /* their text size */
} bars;

static int scale_bars(const ds_scene *s, const ds_scene_layout *L, float fs, bars *b) {
    float p0x, p0y, p1x, p1y;
    if (!ds_scene_project(s, 0, L->bit_offset, 0, &p0x, &p0y) ||
        !ds_scene_project(s, 0, L->bit_offset + 0.1, 0, &p1x, &p1y))
        return 0;
    const double px_per_m = (double)(p0y - p1y) / 0.1;
    const double Xa = s->setup.axial_exaggeration, Xt = s->setup.tool_exaggeration;
    b->x = 14;
    b->yb = (float)s->vp_h - 12;
    b->axial_m = nice_below(0.10 / Xa);
    b->axial_px = (float)(b->axial_m * Xa * px_per_m);
    b->tool_m = s->setup.model == DS_MODEL_TOOL ? nice_below(0.10 / Xt) : 0.0;
    b->tool_px = (float)(b->tool_m * Xt * px_per_m);
    b->tool_yb = b->yb - b->axial_px - 1.4f * fs;
    b->fs = 0.9f * fs;
    return 1;
}

/* The upper bar's top row, less its text's half height. */
static float bars_top(const bars *b) {
    return (b->tool_px > 0 ? b->tool_yb - b->tool_px : b->yb - b->axial_px) - 0.62f * b->fs;
}

/* Rows y[0..n) (in their order down the side) moved apart by at least
 * pitch, none above its lo[i] nor, where there is room, below hi. */
static void spread_rows(float *y, const float *lo, int n, float pitch, float hi) {
    for (int i = 1; i < n; i++)
        if (y[i] < y[i - 1] + pitch) y[i] = y[i - 1] + pitch;
    if (n > 0 && y[n - 1] > hi) y[n - 1] = hi;
    for (int i = n - 2; i >= 0; i--)
        if (y[i] > y[i + 1] - pitch) y[i] = y[i + 1] - pitch;
    for (int i = 0; i < n; i++) {
        const float up = i > 0 ? y[i - 1] + pitch : lo[i];
        if (y[i] < lo[i]) y[i] = lo[i];
        if (y[i] < up) y[i] = up;
    }
}

int ds_scene_labels(const ds_scene *s, const ds_scene_state *st,
                    ds_scene_label out[DS_SCENE_LABELS]) {
    ds_scene_layout L;
    ds_scene_layout_of(s, st, &L);
    const float vw = (float)s->vp_w, vh = (float)s->vp_h, fs = label_size(s);
    const double az = 0.5 * DS_PI + 0.45;
    const double a = s->setup.bit_radius;
    char blades[64];
    snprintf(blades, sizeof blades, "PDC bit, %d blades", s->setup.blades);
    const label tool[] = {
        {"drill collar", COLLAR_R, 0, 1.2, 1.2 - COLLAR_Y0, 2, 0},
        {"antistall tool: upper body", BHA_R, 0, 0.57, 0, 2, 0},
        {"spring (K_b)", SPRING_R + SPRING_WIRE, -DS_PI / 2 + 0.25, 0.9, 0, 2, 1},
        {"helical spline, lower body", MANDREL_R, 0, 0.5 * (SUB_Y1 + HOUSING_BOT), 0, 1, 1},
        {"lower BHA (shortened)", BHA_R, 0, 0.31, 0, 1, 0},
        {blades, 0.88 * a, 0, 0.13, 0, 1, 0},
        {"bottomhole: a step d_n per blade", 0.6 * a, -DS_PI / 2 - 0.3, 0.0, 0, 1, 1},
        {"rock, cut away", ROCK_R, -0.2, -0.12, 0, 0, 1},
    };
    const label bench[] = {
        {"drill collar", COLLAR_R, 0, 1.2, 1.2 - COLLAR_Y0, 1, 0},
        {"BHA: no tool (benchmark)", BHA_R, 0, 0.7, 0, 1, 0},
        {blades, 0.88 * a, 0, 0.13, 0, 1, 0},
        {"bottomhole: a step d_n per blade", 0.6 * a, -DS_PI / 2 - 0.3, 0.0, 0, 1, 1},
        {"rock, cut away", ROCK_R, -0.2, -0.12, 0, 0, 1},
    };
    const int is_tool = s->setup.model == DS_MODEL_TOOL;
    const label *lab = is_tool ? tool : bench;
    const int n_lab =
        is_tool ? (int)(sizeof tool / sizeof tool[0]) : (int)(sizeof bench / sizeof bench[0]);
    float lo[DS_SCENE_LABELS], width[DS_SCENE_LABELS];
    int n = 0;
    for (int i = 0; i < n_lab && n < DS_SCENE_LABELS; i++) {
        const label *l = &lab[i];
        /* silhouettes: left at az + pi/2, right at az - pi/2 */
        double psi =
            (l->right ? az - 0.5 * DS_PI : az + 0.5 * DS_PI) + (l->right ? -1 : 1) * l->psi_off;
        double y = l->y + (l->moves == 1 ? L.bit_offset : l->moves == 2 ? L.upper_offset : 0.0);
        if (l->moves == 1 && l->y < 0.01 && l->r < a) y = surface_y(s, st, L.bit_offset, psi, 0);
        /* the highest row a label takes: on the left below the regime badge */
        const float want = (l->right ? 0.0f : BADGE + badge_height(fs) + 4) + 0.62f * fs;
        float px, py;
        if (!anchor_point(s, l->r * cos(psi), l->r * sin(psi), y, l->slide, want, &px, &py))
            continue;
        if (py < ANCHOR_CLEAR) continue; /* a part out of view all along: no label */
        ds_scene_label *o = &out[n];
        snprintf(o->text, sizeof o->text, "%s", l->text);
        const float w = width[n] = ds_font_measure(o->text, fs).width;
        o->right = l->right;
        o->x = l->right ? vw - 8 : 8;
        o->y = py;
        o->leader_x = l->right ? o->x - w - 6 : o->x + w + 6;
        if ((l->right && o->leader_x < px + 4) || (!l->right && o->leader_x > px - 4))
            o->y = py - 1.6f * fs; /* no room beside the part: the label above its anchor */
        if (o->y < want) o->y = want;
        o->anchor_x = px;
        o->anchor_y = py;
        lo[n] = want;
        n++;
    }
    /* each side's rows, top to bottom, apart by a backing's height and a pixel */
    bars b;
    const float right_hi = vh - 4 - 0.62f * fs;
    const float left_hi = scale_bars(s, &L, fs, &b) ? bars_top(&b) - 4 - 0.62f * fs : right_hi;
    for (int side = 0; side < 2; side++) {
        int idx[DS_SCENE_LABELS], m = 0;
        for (int i = 0; i < n; i++)
            if (out[i].right == side) {
                int j = m++;
                for (; j > 0 && out[idx[j - 1]].y > out[i].y; j--) idx[j] = idx[j - 1];
                idx[j] = i;
            }
        float y[DS_SCENE_LABELS], ylo[DS_SCENE_LABELS];
        for (int j = 0; j < m; j++) {
            y[j] = out[idx[j]].y;
            ylo[j] = lo[idx[j]];
        }
        spread_rows(y, ylo, m, 1.24f * fs + 1.0f, side ? right_hi : left_hi);
        for (int j = 0; j < m; j++) out[idx[j]].y = y[j];
    }
    for (int i = 0; i < n; i++)
        backing_box(out[i].x, out[i].y, width[i], fs, out[i].right, out[i].box);
    return n;
}

void ds_scene_annotate(const ds_scene *s, const ds_scene_state *st, ds_canvas *c) {
    ds_scene_layout L;
    ds_scene_layout_of(s, st, &L);
    const float fs = label_size(s), bfs = fs * 1.15f, badge_h = badge_height(fs);
    const ds_rgba ink = ds_rgb_hex(0x1d2733, 1), lead = ds_rgb_hex(0x1d2733, 0.75f);
    ds_text_style ls_left = {fs, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f};
    ds_text_style ls_right = {fs, DS_ALIGN_RIGHT, DS_VALIGN_MIDDLE, 0.0f};
    ds_line_style leader = ds_line_solid(1.2f, lead);
    ds_scene_label lab[DS_SCENE_LABELS];
    const int n = ds_scene_labels(s, st, lab);
    for (int i = 0; i < n; i++) {
        const ds_scene_label *l = &lab[i];
        fill_backing(c, l->box);
        ds_canvas_text(c, l->text, l->x, l->y, l->right ? &ls_right : &ls_left, ink);
        ds_canvas_line(c, l->leader_x, l->y, l->anchor_x, l->anchor_y, &leader);
    }
    /* the dots last: an anchor can fall in a later label's backing */
    for (int i = 0; i < n; i++)
        ds_canvas_fill_circle(c, lab[i].anchor_x, lab[i].anchor_y, 2.6f, ink);

    /* regime badge */
    const char *name = ds_regime_name(st->regime);
    char up[48];
    size_t k = 0;
    for (; name[k] && k + 1 < sizeof up; k++)
        up[k] = (name[k] >= 'a' && name[k] <= 'z') ? (char)(name[k] - 'a' + 'A') : name[k];
    up[k] = '\0';
    float bw = ds_font_measure(up, bfs).width + 20;
    ds_canvas_fill_rect(c, BADGE, BADGE, bw, badge_h, ds_regime_color(st->regime));
    ds_canvas_text(c, up, BADGE + 10, BADGE + 0.5f * badge_h,
                   &(ds_text_style){bfs, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f},
                   ds_rgb_hex(0xffffff, 1));

    /* scale bars */
    bars bb;
    if (!scale_bars(s, &L, fs, &bb)) return;
    char text[160], len[32];
    const double Xa = s->setup.axial_exaggeration, Xt = s->setup.tool_exaggeration;
    format_length(bb.axial_m, len, sizeof len);
    snprintf(text, sizeof text, "%s: bit motion about its mean, rock relief (\\times%g)", len, Xa);
    scale_bar(c, bb.x, bb.yb, bb.axial_px, text, bb.fs, ink);
    if (bb.tool_px > 0) {
        format_length(bb.tool_m, len, sizeof len);
        snprintf(text, sizeof text, "%s: tool contraction (\\times%g; %.0f mm nominal)%s", len, Xt,
                 s->setup.nominal_contraction * 1e3, L.clamped ? ", clamped" : "");
        scale_bar(c, bb.x, bb.tool_yb, bb.tool_px, text, bb.fs, ink);
    }
}
