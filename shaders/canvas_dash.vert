#version 330 core
// ds_canvas, dashed lines: every 2-D primitive is a quad or triangle in pixel coordinates
// (origin top-left, y down) carrying the frame of the segment it belongs to.
layout(location = 0) in vec2 a_pos;    // pixels
layout(location = 1) in vec2 a_local;  // position along / across the segment [px]
layout(location = 2) in vec3 a_seg;    // segment length, half width, dash distance at start [px]
layout(location = 3) in vec4 a_dash;   // on, off, on, off [px]; x <= 0: solid
layout(location = 4) in vec4 a_color;  // straight alpha

uniform vec2 u_target;  // framebuffer size [px]

out vec2 v_local;
flat out vec3 v_seg;
flat out vec4 v_dash;
flat out vec4 v_color;

void main() {
    v_local = a_local;
    v_seg = a_seg;
    v_dash = a_dash;
    v_color = a_color;
    gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
