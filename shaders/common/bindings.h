// Vertex attribute locations and buffer binding points, shared by C++ and GLSL.
// This file is read by the C++ compiler (engine/render) and by the engine's GLSL #include
// (shaders), so it holds only #define lines with integer literals and // comments.
#ifndef MESOTILE_BINDINGS_H
#define MESOTILE_BINDINGS_H

#define MT_ATTRIB_POSITION 0
#define MT_ATTRIB_NORMAL 1
#define MT_ATTRIB_TANGENT 2
#define MT_ATTRIB_UV 3
#define MT_ATTRIB_CURVATURE 4   // (k11, k12, k22) in the corner's tangent frame, 1/metres
#define MT_ATTRIB_TILE_SCALE 5  // metres per UV unit (|dP/du|, geometric mean of u and v)
#define MT_ATTRIB_REFERENCE 7   // mode reference only: welded s (metres per tile), welded offset (metres), seam flag
#define MT_ATTRIB_MODEL_UV 6    // the model's own TEXCOORD_0, kept beside the tile coordinates (textures = "model")
#define MT_ATTRIB_CURVATURE_RATE 8  // (c111, c112, c122, c222): the tensor's derivative, a cubic form in the corner's frame, 1/metres^2

#define MT_UBO_FRAME 0
#define MT_UBO_OBJECT 1
#define MT_UBO_SURFACE 2
#define MT_UBO_VDM 3
#define MT_UBO_CONES 4  // block Cones of surface/tile_view.glsl: the cones the tile view marks
#define MT_UBO_REFERENCE 5  // block Reference of surface/reference_tessellation.glsl: the tessellation's camera

// Cones (singular points of the tile parametrization) one draw of the tile view marks at most.
#define MT_MAX_CONES 64

// VDM's minification fade (DESIGN 5.8, surface/vdm.frag): where a tile spans fewer pixels than
// MT_VDM_FADE_PIXELS along either screen axis vdm starts fading to normal mapping, and at
// MT_VDM_FADED_PIXELS it is normal mapping (render::largest_tile_pixels warns below it).
#define MT_VDM_FADE_PIXELS 8
#define MT_VDM_FADED_PIXELS 3

// Texture units.
#define MT_TEX_ALBEDO 0
#define MT_TEX_NORMAL 1
#define MT_TEX_HEIGHT 2
#define MT_TEX_VDM 3
#define MT_TEX_VDM_AUX 4
#define MT_TEX_SHADOW 5
#define MT_TEX_OCCLUSION 6     // textures.occlusion_map / orm_map (or the model's occlusionTexture)
#define MT_TEX_ROUGHNESS 7     // textures.roughness_map / orm_map (or the model's metallicRoughnessTexture)
#define MT_TEX_METALLIC 8      // textures.metallic_map / orm_map (likewise)
#define MT_TEX_MODEL_NORMAL 9  // the model's own normal map (textures.normal_map = "model")

#endif
