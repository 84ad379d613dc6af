#version 330 core
// ds_canvas, text: a glyph's quad on whole pixels, its corners on the
// corners of its image in the atlas, so each pixel centre interpolates to
// the centre of its own texel.
layout(location = 0) in vec2 a_pos;    // pixels, on pixel corners
layout(location = 1) in vec2 a_local;  // the atlas texel at this corner
layout(location = 4) in vec4 a_color;  // straight alpha

uniform vec2 u_target;  // framebuffer size [px]

out vec2 v_texel;
flat out vec4 v_color;

void main() {
    v_texel = a_local;
    v_color = a_color;
    gl_Position = vec4(a_pos.x / u_target.x * 2.0 - 1.0, 1.0 - a_pos.y / u_target.y * 2.0, 0.0, 1.0);
}
