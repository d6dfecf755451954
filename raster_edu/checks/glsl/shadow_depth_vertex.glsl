// Shadow pass: the mesh as seen from the light (y flipped like vertex.glsl), depth only.
in vec4 in_light_clip;
void main() {
    gl_Position = vec4(in_light_clip.x, -in_light_clip.y, in_light_clip.z, in_light_clip.w);
}
