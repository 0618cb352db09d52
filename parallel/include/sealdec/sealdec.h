#pragma once
/// @file sealdec.h
/// @brief The whole public API in one include: link sealdec::sealdec (core, io and parallel).
///
/// A pipeline: read a mesh (mesh_io.h), optionally check or repair it (checked_surface.h,
/// surface_repair.h), segment its surface (segment.h) or read a segmentation (seg_io.h),
/// decompose it (decompose.h; many meshes at once: batch.h), write the parts
/// (decomposition_io.h, output_folder.h), check them independently (verify.h), score
/// segmentations (metrics.h), draw them (render.h, png_io.h, html_view.h).

#include "sealdec/batch.h"
#include "sealdec/checked_surface.h"
#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/geometry.h"
#include "sealdec/helper_programs.h"
#include "sealdec/html_view.h"
#include "sealdec/local_repair.h"
#include "sealdec/mesh.h"
#include "sealdec/mesh_io.h"
#include "sealdec/metrics.h"
#include "sealdec/output_folder.h"
#include "sealdec/png_io.h"
#include "sealdec/point_location.h"
#include "sealdec/render.h"
#include "sealdec/resources.h"
#include "sealdec/seg_io.h"
#include "sealdec/segment.h"
#include "sealdec/self_intersect.h"
#include "sealdec/shapes.h"
#include "sealdec/surface_repair.h"
#include "sealdec/topology.h"
#include "sealdec/verify.h"
