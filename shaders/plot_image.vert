#version 330 core
// ds_plot images (heatmap cells, colour bars) that need blending: a quad in
// pixels carrying its texture coordinates; one texel lands on one pixel.
layout(location = 0) in vec2 a_pos;  // pixels, origin top-left
layout(location = 1) in vec2 a_uv;   // texture coordinates, v = 0 on the bottom row

uniform vec2 u_target;  // framebuffer size [px]

out vec2 v_uv;

void main() {
    v_uv = a_uv;
    gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
