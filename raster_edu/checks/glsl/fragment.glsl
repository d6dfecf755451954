// Fragment shader of the OpenGL reference: picks the colour by shading mode (Phong shades here).
in vec3 v_position;
in vec3 v_normal;
in vec3 v_color;
flat in vec3 v_flat_color;
noperspective in vec3 v_color_affine;
noperspective in vec3 v_position_affine;
noperspective in vec3 v_normal_affine;
out vec4 frag;
uniform int shading;
uniform bool affine;
void main() {
    vec3 c;
    if (shading == 0) {
        c = v_flat_color;
    } else if (shading == 1) {
        c = affine ? v_color_affine : v_color;
    } else {
        vec3 p = affine ? v_position_affine : v_position;
        vec3 n = affine ? v_normal_affine : v_normal;
        float len = length(n);
        c = shade(p, len > 0.0 ? n / len : n);
    }
    // Clamped here, before a multisampled framebuffer averages the samples (as raster_edu clamps
    // each sample before its resolve); without multisampling the reader clamps the same values.
    frag = vec4(clamp(c, 0.0, 1.0), 1.0);
}
