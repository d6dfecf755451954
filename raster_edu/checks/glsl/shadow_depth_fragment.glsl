// Shadow pass: no colour output; OpenGL writes the depth.
void main() {}
