"""Ray-traced truth for the GL passes (issue 12): no GL, just exact rays on the same scene.

The reference sees the meshes, model matrices and camera a GL pass uses and computes per
pixel the primary hit (:func:`primary_hits`, to compare with a G-buffer), ambient
occlusion as *accessibility* (:func:`ambient_occlusion`, 1 open, 0 occluded, with its
Monte-Carlo standard error), and refraction through closed meshes (:func:`refraction`,
Snell, exact Fresnel, total internal reflection, internal bounces, then the cube-map
lookup :func:`sample_cube` as GL does it). :func:`compare_images` says how close a
shader's picture is. Rays are cast in NumPy batches through trimesh and Embree.
"""

from __future__ import annotations

from .ao import AOResult, ambient_occlusion, ambient_occlusion_points
from .compare import ImageComparison, compare_images
from .cube import sample_cube
from .refraction import RefractionResult, Sphere, fresnel_dielectric, refract_rays, refraction
from .scene import Hits, Scene, SceneObject, View, camera_rays, primary_hits, scene_scale

__all__ = [
    "AOResult",
    "Hits",
    "ImageComparison",
    "RefractionResult",
    "Scene",
    "SceneObject",
    "Sphere",
    "View",
    "ambient_occlusion",
    "ambient_occlusion_points",
    "camera_rays",
    "compare_images",
    "fresnel_dielectric",
    "primary_hits",
    "refract_rays",
    "refraction",
    "sample_cube",
    "scene_scale",
]
