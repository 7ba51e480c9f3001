#version 450 core
// Shadow-map caster for surfaces without displacement (mode `normal`, plain meshes): depth only.
void main() {}
