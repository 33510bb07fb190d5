"""reachgrasp.geometry: solid shapes, their one compiled signed-distance kernel, packing.

* :mod:`~reachgrasp.geometry.shapes`: :class:`Box`, :class:`Sphere`, :class:`Cylinder`,
  :class:`Capsule`, :class:`Mesh` and their mapping (YAML) form;
* :mod:`~reachgrasp.geometry.kernels`: the shape-code enum and the compiled distance kernel
  used by robot collision, hand legality and obstacle embedding;
* :mod:`~reachgrasp.geometry.packing`: shapes as arrays for those kernels (one rule for
  meshes: their oriented bounding box);
* :mod:`~reachgrasp.geometry.covering`: spheres that cover a primitive;
* :mod:`~reachgrasp.geometry.rigid`: compiled 4x4 rigid-transform products.

Units are metres; a shape's pose is its frame in the parent frame.
"""
