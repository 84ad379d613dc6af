#version 330 core
// ds_canvas, solid lines and fills: coverage from the distance to the
// segment (a capsule, so joins are round and never gap).  Fills use half
// width 1e6: coverage 1 everywhere, edges from multisampling.
in vec2 v_local;
flat in vec2 v_seg;
flat in vec4 v_color;

out vec4 o_color;  // premultiplied

void main() {
    float along = max(max(-v_local.x, v_local.x - v_seg.x), 0.0);
    float d = length(vec2(along, v_local.y));
    float a = v_color.a * clamp(v_seg.y + 0.5 - d, 0.0, 1.0);
    o_color = vec4(v_color.rgb * a, a);
}
