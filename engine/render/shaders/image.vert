// A polygon given in image pixels (x from the left, y from the top) onto the viewport that
// holds the image: u_ydir 1 for a framebuffer read back as is (rows top first), -1 for a window.
in vec2 in_corner;
uniform vec2 u_size;             // image width, height (px)
uniform float u_ydir;
void main() {
    vec2 ndc = in_corner / u_size * 2.0 - 1.0;
    gl_Position = vec4(ndc.x, u_ydir * ndc.y, 0.0, 1.0);
}
