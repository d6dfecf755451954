// Vertex shader of the OpenGL reference: flat and Gouraud shade here, Phong passes attributes on.
in vec4 in_clip;
in vec3 in_position;   // world space
in vec3 in_normal;     // world space, unit
out vec3 v_position;
out vec3 v_normal;
out vec3 v_color;
flat out vec3 v_flat_color;
noperspective out vec3 v_color_affine;
noperspective out vec3 v_position_affine;
noperspective out vec3 v_normal_affine;
uniform int shading;   // 0 flat (attributes are the face centroid and normal), 1 gouraud, 2 phong
void main() {
    gl_Position = vec4(in_clip.x, -in_clip.y, in_clip.z, in_clip.w);   // y flipped: see module doc
    v_position = in_position;
    v_normal = in_normal;
    v_position_affine = in_position;
    v_normal_affine = in_normal;
    vec3 c = shading == 2 ? vec3(0.0) : shade(in_position, in_normal);
    v_color = c;
    v_color_affine = c;
    v_flat_color = c;
}
