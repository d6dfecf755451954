// Per-sample coverage check: each triangle's index, drawn flat (y flipped as in vertex.glsl).
in vec4 in_clip;
in float in_face;
flat out float v_face;
void main() {
    gl_Position = vec4(in_clip.x, -in_clip.y, in_clip.z, in_clip.w);
    v_face = in_face;
}
