#version 330 core
// ds_canvas, text: the coverage kept in the glyph atlas, unfiltered, in
// place of the distance to the strokes that canvas.frag computes.
uniform sampler2D u_atlas;

in vec2 v_texel;
flat in vec4 v_color;

out vec4 o_color;  // premultiplied

void main() {
    float a = v_color.a * texelFetch(u_atlas, ivec2(v_texel), 0).r;
    o_color = vec4(v_color.rgb * a, a);
}
