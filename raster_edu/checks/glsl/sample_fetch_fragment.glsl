// Sample k of each pixel of a multisampled texture goes to channel k (up to 4 samples).
uniform sampler2DMS ids;
uniform int samples;
out vec4 frag;
void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec4 value = vec4(-1.0);
    for (int k = 0; k < samples; ++k) {
        value[k] = texelFetch(ids, pixel, k).r;
    }
    frag = value;
}
