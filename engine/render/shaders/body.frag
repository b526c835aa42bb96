// One program per surface (engine/render/bodies.py, BodyLayer): SURFACE_EMISSIVE (sun, star),
// SURFACE_EARTH, SURFACE_GAS, SURFACE_ICE or SURFACE_ROCKY is defined at compile time, and
// TEXTURED for a body with surface maps. A software rasteriser (llvmpipe) runs every side of a
// branch for every pixel: one program for all of them ran every surface's noise and the map
// lookups for each pixel of every body.
in vec3 v_ray;
flat in vec3 v_center;
flat in vec3 v_shape;
flat in vec3 v_sun;
flat in vec3 v_color;
flat in float v_surface;
flat in mat3 v_world_to_body;
out vec4 f_color;
// Surface maps (engine/render/surfaces.py): equirectangular, prime meridian at the centre column,
// east to the right, north at the top row (t = 0).
uniform int u_textured;          // 1: this draw's body has a day map
uniform int u_has_night;         // a night-lights map
uniform int u_has_clouds;        // a cloud map
uniform sampler2D u_day;
uniform sampler2D u_night;
uniform sampler2D u_clouds;

// Sample an equirectangular map without a seam where longitude wraps: the derivatives come from
// whichever of u and fract(u + 0.5) is continuous at this pixel.
vec4 sample_map(sampler2D tex, vec3 nb) {
    float lon = atan(nb.y, nb.x);
    float lat = asin(clamp(nb.z, -1.0, 1.0));
    vec2 uv = vec2(0.5 + lon / 6.2831853, 0.5 - lat / 3.1415927);
    float u2 = fract(uv.x + 0.5);
    vec2 dx = vec2(dFdx(uv.x), dFdx(uv.y)), dy = vec2(dFdy(uv.x), dFdy(uv.y));
    vec2 dx2 = vec2(dFdx(u2), dx.y), dy2 = vec2(dFdy(u2), dy.y);
    if (abs(dx2.x) + abs(dy2.x) < abs(dx.x) + abs(dy.x)) { dx = dx2; dy = dy2; }
    return textureGrad(tex, uv, dx, dy);
}

// Surface codes (bodies.py): 0 sun, 1 star, 2 earth, 3 gas, 4 ice, 5 rocky.
vec3 albedo(vec3 nb, out float night_glow) {
    night_glow = 0.0;
    float lat = asin(clamp(nb.z, -1.0, 1.0));
#if defined(SURFACE_EARTH)
    {                                            // Earth: oceans, continents, ice caps, clouds
        float land = fbm(nb * 1.7 + vec3(3.1, 0.4, 7.7), 5);
        float veg = fbm(nb * 5.0, 3);
        vec3 ocean = vec3(0.03, 0.10, 0.32) + 0.05 * veg;
        vec3 ground = mix(vec3(0.13, 0.32, 0.10), vec3(0.55, 0.45, 0.28), smoothstep(0.35, 0.7, veg));
        ground = mix(ground, vec3(0.62, 0.52, 0.36), smoothstep(0.1, 0.4, 1.0 - abs(lat) * 2.6) * 0.35);
        bool is_land = land > 0.53;
        vec3 c = is_land ? ground : ocean;
        c = mix(c, vec3(0.92), smoothstep(1.05, 1.2, abs(lat)));
        float cloud = smoothstep(0.52, 0.72, fbm(nb * 3.3 + vec3(11.0, 5.0, 2.0), 5));
        c = mix(c, vec3(0.95), cloud * 0.85);
        // Sparse city lights on land, hidden by clouds.
        night_glow = is_land ? 0.4 * smoothstep(0.66, 0.8, fbm(nb * 40.0, 2)) * (1.0 - cloud) : 0.0;
        return c;
    }
#elif defined(SURFACE_GAS)
    {                                            // gas giant: latitude bands with turbulence
        float turb = fbm(nb * vec3(6.0, 6.0, 2.0), 4);
        float band = 0.5 + 0.5 * sin(lat * 19.0 + turb * 3.0);
        float fine = 0.5 + 0.5 * sin(lat * 57.0 + turb * 5.0);
        vec3 light = v_color * 1.12;
        vec3 dark = v_color * vec3(0.78, 0.62, 0.48);
        return clamp(mix(dark, light, 0.7 * band + 0.3 * fine), 0.0, 1.0);
    }
#elif defined(SURFACE_ICE)
    {                                            // ice giant: faint bands
        float band = 0.5 + 0.5 * sin(lat * 9.0 + fbm(nb * 3.0, 3) * 1.5);
        return v_color * (0.9 + 0.12 * band);
    }
#else
    float n = fbm(nb * 4.0, 5);                  // rocky: mottled plains and highlands
    float m = fbm(nb * 16.0, 3);
    return clamp(v_color * (0.55 + 0.75 * n + 0.25 * (m - 0.5)), 0.0, 1.0);
#endif
}

void main() {
    vec3 d = normalize(v_ray);
    float k = v_shape.x;
    float b = dot(d, v_center);
    vec3 p = v_center - b * d;                   // perpendicular offset: stable for tiny k
    float h2 = k * k - dot(p, p);
    if (h2 < 0.0 || b <= 0.0) discard;
    float s = sqrt(h2);
    float t = v_shape.y / (b + s);               // nearer root, (1 - k^2) / (b + s): no cancellation
    vec3 n = (-p - s * d) / k;                   // outward normal, world axes
    gl_FragDepth = log_depth(log2(max(t, 1e-30)) + v_shape.z);
    vec3 nb = v_world_to_body * n;
#if defined(SURFACE_EMISSIVE)
    {                                            // sun / star: emissive with limb darkening
        float mu = clamp(dot(n, -d), 0.0, 1.0);
        float limb = 1.0 - 0.55 * (1.0 - pow(mu, 0.6));
        float gran = v_surface < 0.5 ? 0.93 + 0.07 * fbm(nb * 40.0, 2) : 1.0;
        f_color = vec4(min(v_color * 1.1 * limb * gran, vec3(1.0)), 1.0);
        return;
    }
#else
    float night_glow;
    vec3 a = albedo(nb, night_glow);
    vec3 night = vec3(1.0, 0.7, 0.35) * night_glow;
#if defined(TEXTURED)
    if (u_textured == 1) {
        a = sample_map(u_day, nb).rgb;
        if (u_has_clouds == 1) {
            float cloud = sample_map(u_clouds, nb).r;
            a = mix(a, vec3(0.95), cloud);
        }
        // Procedural city lights would not match a real map's continents: only a night map's.
        night = u_has_night == 1 ? sample_map(u_night, nb).rgb * 0.6 : vec3(0.0);
        if (u_has_clouds == 1) night *= 1.0 - sample_map(u_clouds, nb).r;
    }
#endif
    float cos_sun = dot(n, v_sun);
    float lit = max(cos_sun, 0.0) * smoothstep(-0.02, 0.08, cos_sun);
    vec3 c = a * (1.05 * lit + 0.012);
    c += night * smoothstep(0.05, -0.15, cos_sun);
    f_color = vec4(min(c, vec3(1.0)), 1.0);
#endif
}
