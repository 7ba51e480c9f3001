// The raw VDM atlas layout (DESIGN section 4), defined once for C++ (engine/vdm) and GLSL (the
// renderer's #include). Only #define lines with integer literals and simple function-like macros.
//
// A baked table has nx x ny texels, n_theta polar angles, n_phi azimuths and n_c curvatures.
// Per curvature slice the raw atlas is one 2D image of n_phi x n_theta patches: patch (phi, theta)
// sits in column phi and row theta. Each patch is the nx x ny texel grid plus a gutter of
// MT_ATLAS_GUTTER wrapped texels on every side (texel i = -1 holds texel nx-1, i = nx holds
// texel 0, ...), so bilinear filtering across the tile border is periodic and exact.
// Slices follow each other (depth of a 3D texture or layers of a 2D array).
//
// theta_max images use the same layout with n_theta = 1 (one row of n_phi patches per slice).
// SVD weight images W_k use it too with n_theta = 1, one image per component k.
#ifndef MESOTILE_ATLAS_LAYOUT_H
#define MESOTILE_ATLAS_LAYOUT_H

#define MT_ATLAS_FORMAT_VERSION 1
#define MT_ATLAS_GUTTER 2
// Mip levels the GPU keeps of the atlas and of the W images: 0..1. The gutter halves with each
// level, so beyond log2(gutter) levels neighbouring patches would bleed into each other; farther
// away the material fades to normal mapping.
#define MT_ATLAS_MAX_MIP_LEVEL 1
// Compressed lookups: at most this many RGBA layers of W (rank + theta_max channels <= 4 x this).
#define MT_VDM_MAX_W_LAYERS 10

// Size of one patch and of one slice image, in texels.
#define MT_ATLAS_PATCH_WIDTH(nx) ((nx) + 2 * MT_ATLAS_GUTTER)
#define MT_ATLAS_PATCH_HEIGHT(ny) ((ny) + 2 * MT_ATLAS_GUTTER)
#define MT_ATLAS_SLICE_WIDTH(nx, n_phi) ((n_phi) * MT_ATLAS_PATCH_WIDTH(nx))
#define MT_ATLAS_SLICE_HEIGHT(ny, n_theta) ((n_theta) * MT_ATLAS_PATCH_HEIGHT(ny))

// Atlas column / row of texel (i, j) of patch (phi, theta); i in [-GUTTER, nx + GUTTER).
#define MT_ATLAS_COLUMN(i, phi, nx) ((phi) * MT_ATLAS_PATCH_WIDTH(nx) + MT_ATLAS_GUTTER + (i))
#define MT_ATLAS_ROW(j, theta, ny) ((theta) * MT_ATLAS_PATCH_HEIGHT(ny) + MT_ATLAS_GUTTER + (j))

// Sample spacings, as stored in the atlas header (docs/VDM.md gives the formulas and their inverses):
// theta_i = theta_end * (1 - (1 - i / (n_theta - 1))^2): dense toward grazing.
#define MT_THETA_SPACING_QUADRATIC_GRAZING 1
// c_j: 0 at index n_neg = (n_c - 1) / 2, c = +-c_max * (distance from n_neg / side count)^2.
#define MT_CURVATURE_SPACING_QUADRATIC 1

#endif
