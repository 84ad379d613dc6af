#version 330 core
// ds_canvas, dashed lines: the capsule coverage of canvas.frag times the
// dash coverage along the polyline.
in vec2 v_local;
flat in vec3 v_seg;
flat in vec4 v_dash;
flat in vec4 v_color;

out vec4 o_color;  // premultiplied

// Signed distance inside the dash "on" intervals [0, a] and [a+b, a+b+c]
// of a period a+b+c+d, + 0.5 so a dash end is anti-aliased over one pixel.
float dash_coverage(float s) {
    float period = v_dash.x + v_dash.y + v_dash.z + v_dash.w;
    float t = mod(s, period);
    float on2 = v_dash.x + v_dash.y;
    float in1 = min(t, v_dash.x - t);
    float in2 = min(t - on2, on2 + v_dash.z - t);
    float in3 = t - period;  // the next period's first dash, for the fade-in before it
    float inside = max(max(in1, in2), in3);
    return clamp(inside + 0.5, 0.0, 1.0);
}

void main() {
    float len = v_seg.x;
    float along = max(max(-v_local.x, v_local.x - len), 0.0);
    float d = length(vec2(along, v_local.y));
    float cov = clamp(v_seg.y + 0.5 - d, 0.0, 1.0);
    if (v_dash.x > 0.0) cov *= dash_coverage(v_seg.z + clamp(v_local.x, 0.0, len));
    float a = v_color.a * cov;
    o_color = vec4(v_color.rgb * a, a);
}
