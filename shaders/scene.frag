#version 330 core
// ds_scene: two-light Blinn-Phong with a hemispheric ambient, double sided
// (cut-away parts show their inside darker).  PATTERN adds a procedural
// pattern in object space, so a rotating part carries its marks with it:
//   0 plain, 1 helical spline grooves, 2 rock strata, 3 axial stripes.
// It is defined when the program is built, one program per pattern:
// llvmpipe runs every branch of an if on a uniform, so each fragment would
// pay for all three patterns.
#ifndef PATTERN
#define PATTERN 0
#endif
in vec3 v_world;
in vec3 v_normal;
in vec3 v_obj;

uniform vec3 u_color;
uniform float u_specular;   // 0..1
uniform float u_shininess;
uniform vec4 u_pattern;     // pattern 1: lead [m], starts, phase [rad], y offset [m]
                            // pattern 2: band spacing [m], y offset [m]; 3: stripes, phase
uniform vec3 u_eye;

out vec4 o_color;

const vec3 KEY = vec3(-0.45, 0.75, 0.48);
const vec3 FILL = vec3(0.75, 0.25, 0.35);

void main() {
    vec3 n = normalize(v_normal);
    float inside = gl_FrontFacing ? 1.0 : 0.55;
    if (!gl_FrontFacing) n = -n;
    vec3 base = u_color;
    float spec = u_specular;
#if PATTERN == 1
    // grooves along the helix y = lead * (angle / 2 pi) for each start
    float ang = atan(v_obj.z, v_obj.x) - u_pattern.z;
    float s = fract(((v_obj.y - u_pattern.w) / u_pattern.x - ang / 6.2831853) * u_pattern.y);
    float groove = smoothstep(0.0, 0.08, s) * (1.0 - smoothstep(0.30, 0.38, s));
    base *= mix(1.0, 0.45, groove);
    spec *= 1.0 - 0.7 * groove;
#elif PATTERN == 2
    float y = (v_world.y - u_pattern.y) / u_pattern.x;
    float band = 0.5 + 0.5 * sin(6.2831853 * y + 1.7 * sin(2.3 * y));
    base *= 0.86 + 0.14 * band;
#elif PATTERN == 3
    float ang = atan(v_obj.z, v_obj.x) - u_pattern.y;
    float s = fract(ang / 6.2831853 * u_pattern.x);
    base *= mix(1.0, 0.55, step(0.9, s));
#endif
    vec3 v = normalize(u_eye - v_world);
    vec3 key = normalize(KEY), fill = normalize(FILL);
    float dk = max(dot(n, key), 0.0), df = max(dot(n, fill), 0.0);
    float hemi = 0.5 + 0.5 * n.y;
    vec3 ambient = base * mix(0.22, 0.36, hemi);
    vec3 diffuse = base * (0.72 * dk + 0.28 * df);
    float sk = pow(max(dot(n, normalize(key + v)), 0.0), u_shininess);
    float sf = pow(max(dot(n, normalize(fill + v)), 0.0), u_shininess);
    vec3 c = (ambient + diffuse) * inside + vec3(spec * (0.55 * sk + 0.2 * sf)) * inside;
    o_color = vec4(c, 1.0);
}
