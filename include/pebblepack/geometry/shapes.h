#pragma once

// Every container shape (the alternatives of geometry::ShapeRef), for code that visits them.

#include "pebblepack/geometry/annulus.h"
#include "pebblepack/geometry/box.h"
#include "pebblepack/geometry/conical_cylinder.h"
#include "pebblepack/geometry/container.h"
#include "pebblepack/geometry/cylinder.h"
#include "pebblepack/geometry/periodic_box.h"
#include "pebblepack/geometry/spherical_container.h"
#include "pebblepack/geometry/triangle_mesh.h"
