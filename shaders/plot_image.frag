#version 330 core
// ds_plot images: texel (x, y) of a premultiplied RGBA image, rows top-down,
// lands on pixel (origin.x + x, origin.y + y) exactly (no filtering).
uniform sampler2D u_image;
uniform vec2 u_origin;   // the image's top-left pixel, top-down [px]
uniform float u_height;  // framebuffer height [px]

out vec4 o_color;  // premultiplied

void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x - u_origin.x), int(u_height - gl_FragCoord.y - u_origin.y));
    o_color = texelFetch(u_image, p, 0);
}
