#version 330 core
// ds_scene background: a vertical gradient over the viewport.
layout(location = 0) in vec2 a_pos;  // -1..1
out float v_t;
void main() {
    v_t = 0.5 + 0.5 * a_pos.y;
    gl_Position = vec4(a_pos, 0.999, 1.0);
}
