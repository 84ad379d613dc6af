#version 330 core
// ds_plot images (heatmap cells, colour bars): a quad in pixels; the
// fragment shader reads one texel per pixel.
layout(location = 0) in vec2 a_pos;  // pixels, origin top-left

uniform vec2 u_target;  // framebuffer size [px]

void main() {
    gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
