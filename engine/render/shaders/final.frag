// Final pass: one output pixel -> one direction -> the cube map (a real samplerCube).
// Pixel convention: p (x, y) is (column + 0.5, row-from-top + 0.5) of the image. Into the
// renderer's framebuffer p is gl_FragCoord as it is (the image is read back without flipping:
// numpy row 0 = first row in memory = GL y 0); into a window's framebuffer (rows bottom first)
// u_origin and u_ydir flip it. FISHEYE or EQUIRECT is defined at compile time: a software
// rasteriser (llvmpipe) would run both sides of a branch on a uniform for every pixel.
// Each pixel's direction is worked out here, every frame: on llvmpipe a table of them read per
// pixel (16 bytes) cost more than the trigonometry (docs/rendering.md, "Live output").
// The fisheye's projector frame (circle, turn, flips) comes from projector.glsl.
uniform samplerCube u_cube;
uniform vec2 u_size;             // output width, height (px)
uniform vec2 u_origin;           // target px of the image's top-left corner (0, 0: the framebuffer)
uniform float u_ydir;            // 1: rows top first (the framebuffer), -1: bottom first (a window)
uniform float u_half_fov;        // fisheye: rad at the rim
uniform mat3 u_dome_to_cube;     // columns: dome R, F, Z in cube axes
uniform mat3 u_cam_to_cube;      // equirectangular: camera-local -> cube axes
uniform float u_fade;            // 0 = unchanged, 1 = black
out vec4 f_color;

const float PI = 3.14159265358979;

// The cube-map direction of image point p; false outside the picture (the fisheye's circle).
bool pixel_direction(vec2 p, out vec3 dir) {
#ifdef FISHEYE
    vec2 q = frame_to_disc(p);
    float rho = length(q);
    if (rho > 1.0) { dir = vec3(0.0); return false; }
    float theta = rho * u_half_fov;
    vec2 az = rho > 0.0 ? q / rho : vec2(0.0);
    dir = u_dome_to_cube * vec3(sin(theta) * az, cos(theta));
#else
    if (u_flip.x) p.x = u_size.x - p.x;
    if (u_flip.y) p.y = u_size.y - p.y;
    float lon = (p.x / u_size.x - 0.5) * 2.0 * PI;
    float lat = (0.5 - p.y / u_size.y) * PI;
    vec3 cam = vec3(cos(lat) * sin(lon), sin(lat), -cos(lat) * cos(lon));
    dir = u_cam_to_cube * cam;
#endif
    return true;
}

void main() {
    vec2 p = vec2(gl_FragCoord.x - u_origin.x, u_ydir * (gl_FragCoord.y - u_origin.y));
    vec3 dir;
    if (!pixel_direction(p, dir)) { f_color = vec4(0.0, 0.0, 0.0, 1.0); return; }
    vec3 c = texture(u_cube, dir).rgb;
    f_color = vec4(c * (1.0 - u_fade), 1.0);
}
