// Vertex attribute locations and buffer binding points, shared by C++ and GLSL.
// This file is read by the C++ compiler (engine/render) and by the engine's GLSL #include
// (shaders), so it holds only #define lines with integer literals and // comments.
#ifndef MESOTILE_BINDINGS_H
#define MESOTILE_BINDINGS_H

#define MT_ATTRIB_POSITION 0
#define MT_ATTRIB_NORMAL 1
#define MT_ATTRIB_TANGENT 2
#define MT_ATTRIB_UV 3

#define MT_UBO_FRAME 0
#define MT_UBO_OBJECT 1

#endif
