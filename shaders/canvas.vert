#version 330 core
// ds_canvas, solid lines and fills: the same vertices as canvas_dash.vert
// without the dash attributes, so llvmpipe sets up fewer inputs per
// triangle (the main cost of many small primitives).
layout(location = 0) in vec2 a_pos;    // pixels
layout(location = 1) in vec2 a_local;  // position along / across the segment [px]
layout(location = 2) in vec3 a_seg;    // segment length, half width, (dash distance) [px]
layout(location = 4) in vec4 a_color;  // straight alpha

uniform vec2 u_target;  // framebuffer size [px]

out vec2 v_local;
flat out vec2 v_seg;
flat out vec4 v_color;

void main() {
    v_local = a_local;
    v_seg = a_seg.xy;
    v_color = a_color;
    gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
