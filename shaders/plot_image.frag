#version 330 core
// ds_plot images: a premultiplied RGBA texture, rows bottom-up, sampled at
// texel centres (nearest): the plainest textured quad, which llvmpipe
// draws on its fast path for copies.
uniform sampler2D u_image;

in vec2 v_uv;
out vec4 o_color;  // premultiplied

void main() {
    o_color = texture(u_image, v_uv);
}
