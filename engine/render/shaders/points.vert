// Stars (directions only) and markers (direction + log2 distance): round points.
in vec3 in_dir;
in vec3 in_color;
in float in_size;
in float in_intensity;
in float in_log2dist;    // stars: a huge value (drawn as background)
uniform float u_size_scale;
uniform float u_depth_bias;
uniform float u_quality;     // the cube faces' resolution share (1: the settings' own)
out vec3 v_color;
out float v_intensity;
flat out float v_size;

void main() {
    // Kept just inside the far plane: a point exactly on it may be clipped away.
    gl_Position = project(in_dir, clamp(log_depth(in_log2dist) - u_depth_bias, 0.0, 0.99999));
    v_size = max(in_size * u_size_scale, 1.0);
    gl_PointSize = v_size + 1.0;
    v_color = in_color;
    // Below quality 1 (coarser cube faces) a point held at one face pixel would spread over
    // more output pixels and brighten the sky: its light is kept as at full quality (exactly
    // 1 at quality 1: the same two numbers divided).
    float full_scale = u_size_scale / u_quality;
    float gain = (max(in_size * full_scale, 1.0) / full_scale) / (v_size / u_size_scale);
    v_intensity = in_intensity * gain * gain;
}
