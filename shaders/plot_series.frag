#version 330 core
// ds_plot dense series: the line is the union of vertical spans, one per
// pixel column (the min/max of the polyline over that column), widened by a
// disc of the line's half width (at most 1.5 px, see DENSE_MAX_WIDTH).
// Coverage comes from the distance to the nearest span, as in canvas.frag,
// so the edge is anti-aliased without MSAA.  Each column holds its own
// span (xy) and the union of its two neighbours' spans (zw), so one read
// serves a pixel.  (The union over-covers only where the column's own span
// covers anyway, because a connected line's span touches both neighbours.)
// No loop over wider neighbourhoods: llvmpipe pays for one even when it
// runs zero times.
layout(std140) uniform Columns {
    vec4 u_spans[1024];  // PIECE in plot.c; [px, top-down]; empty: (1e15, -1e15)
};
uniform float u_x0;      // pixel x of the left edge of u_spans[0]
uniform float u_height;  // framebuffer height [px] (gl_FragCoord is bottom-up)
uniform float u_hw;      // half line width [px], <= 1.5
uniform vec4 u_color;    // straight alpha

out vec4 o_color;  // premultiplied

// 0 inside the span, else the distance to it (huge for an empty one)
float gap(vec2 r, float y) { return max(max(r.x - y, y - r.y), 0.0); }

void main() {
    float y = u_height - gl_FragCoord.y;
    int c = clamp(int(gl_FragCoord.x - u_x0), 0, 1023);
    vec4 t = u_spans[c];
    float d0 = gap(t.xy, y), d1 = gap(t.zw, y);
    float best = min(d0 * d0, 1.0 + d1 * d1);
    float a = u_color.a * clamp(u_hw + 0.5 - sqrt(best), 0.0, 1.0);
    if (a <= 0.0) discard;
    o_color = vec4(u_color.rgb * a, a);
}
