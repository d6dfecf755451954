flat in float v_face;
out vec4 frag;
void main() {
    frag = vec4(v_face, 0.0, 0.0, 1.0);
}
