// The lighting equation of raster_edu.lighting, written again in GLSL as an independent check.
uniform vec3 eye;
uniform vec3 view_dir;
uniform bool orthographic;
uniform vec3 mat_color;
uniform vec3 mat_specular;
uniform float ka;
uniform float kd;
uniform float ks;
uniform float shininess;
uniform int model;            // raster_edu.reflection.MODELS: 0 lambert, 1 phong, 2 blinn-phong,
                              // 3 gaussian, 4/5 normalized phong/blinn-phong, 6 cook-torrance,
                              // 7 oren-nayar, 8 ward, 9 lafortune, 10 torrance-sparrow
uniform float gauss_m;
uniform float roughness;
uniform float f0;             // after ior and metallic
uniform int distribution;     // 0 beckmann, 1 ggx
uniform int geometry;         // 0 cook-torrance, 1 smith-ggx
uniform int denominator;      // 0 pi, 1 four
uniform float sigma;
uniform float alpha_x;
uniform float alpha_y;
uniform vec3 tangent_axis;
uniform float ts_ior;         // Torrance-Sparrow: refractive index, and the Gaussian facets' normalisation
uniform float ts_norm;
uniform int n_lobes;          // Lafortune: lobes (Cx, Cy, Cz, n)
uniform vec4 lobes[4];
uniform vec3 ambient;
uniform int n_lights;
// MAX_LIGHTS is defined by raster_edu/opengl.py, which prepends it to this file.
uniform int light_type[MAX_LIGHTS];    // 0 directional, 1 point, 2 spot, 3 area-light sample
uniform vec3 light_color[MAX_LIGHTS];  // colour times intensity (an area sample's share of it)
uniform vec3 light_position[MAX_LIGHTS];
uniform vec3 light_direction[MAX_LIGHTS]; // where the light travels: spot axis, panel normal
uniform vec3 light_attenuation[MAX_LIGHTS];
uniform vec2 light_cone[MAX_LIGHTS];   // cos(inner), cos(outer) of a spot light
// Shadows, per light: its first layer in shadow_maps and how many it has, 1 (directional, spot)
// or 6 (point light or area sample: cube faces +x -x +y -y +z -z); first < 0 casts no shadow.
uniform ivec2 light_shadow[MAX_LIGHTS];
uniform bool shadow_radial[MAX_LIGHTS];   // perspective maps: distance from the light; else along its axis
uniform vec3 shadow_centre[MAX_LIGHTS];   // the light's position (cube faces are picked around it)
uniform vec4 shadow_axis[MAX_LIGHTS];     // orthographic: distance along the light = dot(axis, (p, 1))
uniform vec2 shadow_texel[MAX_LIGHTS];    // texel width = x + y * distance
uniform vec3 shadow_bias;                 // constant, slope, pcf radius (the same for every light)
uniform sampler2DArray shadow_maps;       // window depths, rendered by this reference from the lights
// Row m holds layer m's matrices as columns: texels 0-3 world -> clip (not y-flipped), 4-7 the inverse.
uniform sampler2D shadow_matrices;

float cone_falloff(float c, float c_inner, float c_outer) {
    if (c >= c_inner) return 1.0;
    if (c <= c_outer) return 0.0;
    float t = (c - c_outer) / (c_inner - c_outer);
    return t * t * (3.0 - 2.0 * t);
}

// How far from light i a point is, in the measure its maps store.
float light_distance(int i, vec3 q) {
    return shadow_radial[i] ? distance(q, shadow_centre[i]) : dot(shadow_axis[i], vec4(q, 1.0));
}

// The cube face that the ray from the light through p leaves by: its largest coordinate
// (the first of equals), on the positive or negative side.
int cube_face(vec3 d) {
    vec3 a = abs(d);
    int axis = 0;
    float largest = a.x;
    if (a.y > largest) { axis = 1; largest = a.y; }
    if (a.z > largest) axis = 2;
    return 2 * axis + (d[axis] < 0.0 ? 1 : 0);
}

// Layer m's world -> clip matrix (first = 0) or its inverse (first = 4).
mat4 layer_matrix(int m, int first) {
    return mat4(texelFetch(shadow_matrices, ivec2(first, m), 0),
                texelFetch(shadow_matrices, ivec2(first + 1, m), 0),
                texelFetch(shadow_matrices, ivec2(first + 2, m), 0),
                texelFetch(shadow_matrices, ivec2(first + 3, m), 0));
}

// The distance stored by texel (col, row) of layer m (a map of light i): the surface point its
// centre saw, found by taking the texel centre and its depth back through the light's projection.
float texel_distance(int i, int m, ivec2 texel, int size, mat4 unproject) {
    float depth = texelFetch(shadow_maps, ivec3(texel, m), 0).r;
    if (depth >= 1.0) return 1e30;   // the light sees nothing there
    // The maps were drawn y-flipped: texel row r spans NDC y from 1 - 2r/S down to 1 - 2(r+1)/S.
    vec2 ndc = vec2(2.0 * (float(texel.x) + 0.5) / float(size) - 1.0,
                    1.0 - 2.0 * (float(texel.y) + 0.5) / float(size));
    vec4 q = unproject * vec4(ndc, 2.0 * depth - 1.0, 1.0);
    return light_distance(i, q.xyz / q.w);
}

// The fraction of light i (reaching p from direction l) that its shadow maps let through.
float shadow_factor(int i, vec3 p, vec3 n, vec3 l) {
    float cos_theta = dot(n, l);
    if (cos_theta <= 0.0) return 1.0;
    float tan_theta = min(sqrt(max(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta, 10.0);
    int m = light_shadow[i].x + (light_shadow[i].y == 6 ? cube_face(p - shadow_centre[i]) : 0);
    vec4 clip = layer_matrix(m, 0) * vec4(p, 1.0);
    if (clip.w <= 0.0) return 1.0;
    mat4 unproject = layer_matrix(m, 4);
    int size = textureSize(shadow_maps, 0).x;
    // Window coordinates, clamped a texel beyond the map so that the int conversion stays small.
    vec2 window = clamp((clip.xy / clip.w + 1.0) * 0.5 * float(size), -1.0, float(size) + 1.0);
    int col = int(floor(window.x));
    int row = size - 1 - int(floor(window.y));
    float d = light_distance(i, p);
    float bias = shadow_bias.x + shadow_bias.y * (shadow_texel[i].x + shadow_texel[i].y * d) * tan_theta;
    int radius = int(shadow_bias.z);
    float lit = 0.0;
    for (int dr = -radius; dr <= radius; ++dr) {
        for (int dc = -radius; dc <= radius; ++dc) {
            // Taps off the map read its edge texel, as raster_edu's lookup does.
            ivec2 texel = clamp(ivec2(col + dc, row + dr), ivec2(0), ivec2(size - 1));
            if (d - bias <= texel_distance(i, m, texel, size, unproject)) lit += 1.0;
        }
    }
    float side = float(2 * radius + 1);
    return lit / (side * side);
}

const float PI = 3.14159265358979;

// Microfacet specular, written from the papers (not from reflection.py): the BRDF
// F D G / (k (N.V)(N.L)) times PI (N.L), i.e. PI F D G / (k N.V).
float microfacet(float nl, float nv, float nh, float vh) {
    if (nv <= 0.0 || nh <= 0.0) return 0.0;
    float r2 = roughness * roughness;
    float d;
    if (distribution == 1) {
        float t = 1.0 + nh * nh * (r2 - 1.0);
        d = r2 / (PI * t * t);
    } else {
        float c2 = nh * nh;
        d = exp((c2 - 1.0) / (c2 * r2)) / (PI * r2 * c2 * c2);
    }
    float g;
    if (geometry == 1) {
        float gl = 2.0 * nl / (nl + sqrt(r2 + (1.0 - r2) * nl * nl));
        float gv = 2.0 * nv / (nv + sqrt(r2 + (1.0 - r2) * nv * nv));
        g = gl * gv;
    } else {
        g = vh > 0.0 ? clamp(min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh), 0.0, 1.0) : 0.0;
    }
    float fresnel = f0 + (1.0 - f0) * pow(1.0 - clamp(vh, 0.0, 1.0), 5.0);
    return PI * fresnel * d * g / ((denominator == 0 ? PI : 4.0) * nv);
}

// Oren-Nayar with the angles themselves (reflection.py uses their sines and cosines).
float oren_nayar(vec3 n, vec3 l, vec3 v, float nl) {
    float nv = dot(n, v);
    float s2 = sigma * sigma;
    float theta_i = acos(clamp(nl, -1.0, 1.0));
    float theta_r = acos(clamp(nv, 0.0, 1.0));
    vec3 lt = l - nl * n;
    vec3 vt = v - nv * n;
    float len = length(lt) * length(vt);
    float cos_phi = len > 1e-6 ? dot(lt, vt) / len : 0.0;
    float a = 1.0 - 0.5 * s2 / (s2 + 0.33);
    float b = 0.45 * s2 / (s2 + 0.09);
    return nl * (a + b * max(cos_phi, 0.0) * sin(max(theta_i, theta_r)) * tan(min(theta_i, theta_r)));
}

// The tangent T of a mesh without UVs (Ward, Lafortune): across tangent_axis, or across the
// coordinate axis least aligned with n where the two are parallel.
vec3 tangent(vec3 n) {
    vec3 t = cross(tangent_axis, n);
    if (dot(t, t) < 1e-12) {
        vec3 an = abs(n);
        vec3 e = an.y <= an.z ? vec3(0, 1, 0) : vec3(0, 0, 1);
        if (an.x <= an.y && an.x <= an.z) e = vec3(1, 0, 0);
        t = cross(e, n);
    }
    return normalize(t);
}

float ward(vec3 n, vec3 h, float nl, float nv, float nh) {
    if (nv <= 0.0 || nh <= 0.0) return 0.0;
    vec3 t = tangent(n);
    vec3 b = cross(n, t);
    float x = dot(h, t) / alpha_x;
    float y = dot(h, b) / alpha_y;
    return exp(-(x * x + y * y) / (nh * nh)) * sqrt(nl / nv) / (4.0 * alpha_x * alpha_y);
}

// Lafortune et al. 1997: a sum of cosine lobes over the products of L's and V's local coordinates.
float lafortune(vec3 n, vec3 l, vec3 v, float nl) {
    vec3 t = tangent(n);
    vec3 b = cross(n, t);
    vec3 prod = vec3(dot(l, t) * dot(v, t), dot(l, b) * dot(v, b), nl * dot(v, n));
    float f = 0.0;
    for (int i = 0; i < n_lobes; ++i) {
        float base = dot(lobes[i].xyz, prod);
        if (base > 0.0) f += pow(base, lobes[i].w);
    }
    return PI * f * nl;
}

// Fresnel's equations for unpolarised light, from the s and p amplitudes (Snell's law for the
// refracted angle), entering a medium of index eta from air.
float fresnel_sp(float cos_i, float eta) {
    float sin_t = sqrt(max(1.0 - cos_i * cos_i, 0.0)) / eta;
    if (sin_t >= 1.0) return 1.0;
    float cos_t = sqrt(1.0 - sin_t * sin_t);
    float rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    float rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

// Torrance & Sparrow 1967: Gaussian facet angles, V-cavities, exact Fresnel; F D G / (4 N.L N.V).
float torrance_sparrow(float nl, float nv, float nh, float vh) {
    if (nv <= 0.0 || vh <= 0.0 || nh <= 0.0) return 0.0;
    float angle = acos(min(nh, 1.0)) / roughness;
    float d = exp(-angle * angle) / ts_norm;
    float g = min(1.0, min(2.0 * nh * nv / vh, 2.0 * nh * nl / vh));
    return PI * fresnel_sp(min(vh, 1.0), ts_ior) * d * g / (4.0 * nv);
}

vec3 shade(vec3 p, vec3 n) {
    vec3 v = orthographic ? -view_dir : normalize(eye - p);
    vec3 c = ka * ambient * mat_color;
    for (int i = 0; i < n_lights; ++i) {
        vec3 l;
        float att = 1.0;
        if (light_type[i] == 0) {
            l = -light_direction[i];
        } else {
            vec3 to_light = light_position[i] - p;
            float d = length(to_light);
            l = to_light / d;
            vec3 k = light_attenuation[i];
            att = 1.0 / (k.x + k.y * d + k.z * d * d);
        }
        if (light_type[i] == 2) {
            att *= cone_falloff(dot(-l, light_direction[i]), light_cone[i].x, light_cone[i].y);
        } else if (light_type[i] == 3) {
            // A patch of a Lambertian panel: it emits with the cosine between its normal and the
            // way to p, and nothing from its back.
            att *= max(dot(light_direction[i], -l), 0.0);
        }
        if (light_shadow[i].x >= 0) {
            att *= shadow_factor(i, p, n, l);
        }
        float n_dot_l = dot(n, l);
        float diff = max(n_dot_l, 0.0);
        float spec = 0.0;
        if (n_dot_l > 0.0) {
            vec3 h = normalize(l + v);
            float r_dot_v = dot(2.0 * n_dot_l * n - l, v);
            float n_dot_h = dot(n, h);
            float n_dot_v = dot(n, v);
            if (model == 1) {
                spec = pow(max(r_dot_v, 0.0), shininess);
            } else if (model == 2) {
                spec = pow(max(n_dot_h, 0.0), shininess);
            } else if (model == 3) {
                float angle = acos(clamp(n_dot_h, -1.0, 1.0)) / gauss_m;
                spec = exp(-angle * angle);
            } else if (model == 4) {
                spec = (shininess + 2.0) / 2.0 * pow(max(r_dot_v, 0.0), shininess) * n_dot_l;
            } else if (model == 5) {
                spec = (shininess + 8.0) / 8.0 * pow(max(n_dot_h, 0.0), shininess) * n_dot_l;
            } else if (model == 6) {
                spec = microfacet(n_dot_l, n_dot_v, n_dot_h, dot(v, h));
            } else if (model == 7) {
                diff = oren_nayar(n, l, v, n_dot_l);
            } else if (model == 8) {
                spec = ward(n, h, n_dot_l, n_dot_v, n_dot_h);
            } else if (model == 9) {
                spec = lafortune(n, l, v, n_dot_l);
            } else if (model == 10) {
                spec = torrance_sparrow(n_dot_l, n_dot_v, n_dot_h, dot(v, h));
            }
        }
        c += att * light_color[i] * (kd * mat_color * diff + ks * mat_specular * spec);
    }
    return clamp(c, 0.0, 1.0);
}
