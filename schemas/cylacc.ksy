meta:
  id: cylacc
  title: cylacc archive, version 1.5
  file-extension: cylacc
  endian: le
  license: CC0-1.0
doc: |
  The .cylacc archive: a 256-byte header, a table of section entries at offset 256, and
  sections on 4096-byte boundaries, each parsed into the records of its kind. schemas/ARCHIVE.md
  is the specification; rules a parser cannot express (checksums, overlaps, padding, index
  ranges, the traversals) are stated there and checked by cylacc-validate.

  Section bodies are decoded by the custom process `section_codec(codec)`: codec 0 returns
  the stored bytes, codec 1 decodes one zstd frame (RFC 8878). Kaitai Struct has no zstd of its
  own, so a user of the generated parser supplies that processor (in Python, a module
  `section_codec` with a class `SectionCodec(codec)` whose `decode(data)` returns the bytes).
seq:
  - id: header
    type: header
    size: 256
instances:
  section_table:
    pos: header.section_table_offset
    size: header.section_entry_size
    type: section_entry
    repeat: expr
    repeat-expr: header.section_count
types:
  header:
    seq:
      - id: magic
        contents: [0x89, 0x43, 0x59, 0x4c, 0x0d, 0x0a, 0x1a, 0x0a]
      - id: major
        type: u2
        valid: 1
      - id: minor
        type: u2
      - id: section_entry_size
        type: u4
      - id: required_features
        type: u8
      - id: optional_features
        type: u8
      - id: file_size
        type: u8
      - id: section_table_offset
        type: u8
      - id: section_count
        type: u4
      - id: reserved0
        type: u4
      - id: axis_origin
        type: vec3d
      - id: axis_e1
        type: vec3d
      - id: axis_e2
        type: vec3d
      - id: axis_e3
        type: vec3d
      - id: table_checksum
        type: u8
      - id: reserved1
        size: 88
      - id: header_checksum
        type: u8
  vec3d:
    seq:
      - id: x
        type: f8
      - id: y
        type: f8
      - id: z
        type: f8
  vec3f:
    seq:
      - id: x
        type: f4
      - id: y
        type: f4
      - id: z
        type: f4
  vec3u:
    seq:
      - id: x
        type: u4
      - id: y
        type: u4
      - id: z
        type: u4
  section_entry:
    seq:
      - id: kind
        type: u4
        enum: section_kind
      - id: flags
        type: u2
      - id: codec
        type: u1
        enum: codec
      - id: element_type
        type: u1
        enum: element_type
      - id: stride
        type: u4
      - id: frame_id
        type: u4
      - id: field_id
        type: u4
      - id: reserved0
        type: u4
      - id: count
        type: u8
      - id: offset
        type: u8
      - id: stored_size
        type: u8
      - id: uncompressed_size
        type: u8
      - id: checksum
        type: u8
      - id: reserved1
        size: 32
    instances:
      is_required:
        value: (flags & 1) != 0
      is_gpu_bindable:
        value: (flags & 2) != 0
      body:
        io: _root._io
        pos: offset
        size: stored_size
        doc: the stored bytes (one zstd frame when codec is zstd)
      content:
        io: _root._io
        pos: offset
        size: stored_size
        process: section_codec(codec.to_i)
        type:
          switch-on: kind
          cases:
            'section_kind::metadata': json_text
            'section_kind::positions': position_array
            'section_kind::hexes': hex_array
            'section_kind::cell_neighbours': cell_neighbours_array
            'section_kind::periodic_turns': periodic_turn_array
            'section_kind::position_residuals': position_residual_array
            'section_kind::double_cells': u32_array
            'section_kind::cell_aabbs': cell_aabb_array
            'section_kind::cell_cyl_boxes': cell_cyl_box_array
            'section_kind::field_values': f32_array
            'section_kind::field_names': json_text
            'section_kind::field_tuples': f32_array
            'section_kind::field_tuple_names': json_text
            'section_kind::cart_grid_header': grid_header_array
            'section_kind::cart_grid_top_cells': grid_top_cell_array
            'section_kind::cart_grid_leaf_ranges': grid_leaf_array
            'section_kind::cart_grid_refs': u32_array
            'section_kind::cyl_grid_header': grid_header_array
            'section_kind::cyl_grid_top_cells': grid_top_cell_array
            'section_kind::cyl_grid_leaf_ranges': grid_leaf_array
            'section_kind::cyl_grid_refs': u32_array
            'section_kind::cart_bvh_header': bvh_header_array
            'section_kind::cart_bvh_nodes': bvh_node_array
            'section_kind::cart_bvh_leaf_refs': u32_array
            'section_kind::cyl_bvh_header': bvh_header_array
            'section_kind::cyl_bvh_nodes': bvh_node_array
            'section_kind::cyl_bvh_leaf_refs': u32_array
            'section_kind::boundary_surface': boundary_surface
            'section_kind::bake_metadata': json_text
        doc: |
          The decoded section parsed into its records; raw bytes for a kind this description
          does not know (ignored by readers unless the entry's required flag is set).

  # The section contents. Every kind but the boundary surface and the JSON texts is an array
  # of `count` equal records filling the decoded bytes.
  json_text:
    seq:
      - id: text
        type: str
        size-eos: true
        encoding: UTF-8
  position_array:
    seq:
      - id: records
        type: vec3f
        repeat: eos
  hex_array:
    seq:
      - id: records
        type: hex
        repeat: eos
  cell_neighbours_array:
    seq:
      - id: records
        type: cell_neighbours
        repeat: eos
  periodic_turn_array:
    seq:
      - id: records
        type: periodic_turn
        repeat: eos
  position_residual_array:
    doc: |
      Two-float positions: vertex v's coordinate is positions[v] + records[v], summed in f64;
      each residual finite and at most half the f32 spacing at its position.
    seq:
      - id: records
        type: vec3f
        repeat: eos
  cell_aabb_array:
    seq:
      - id: records
        type: cell_aabb
        repeat: eos
  cell_cyl_box_array:
    seq:
      - id: records
        type: cell_cyl_box
        repeat: eos
  f32_array:
    seq:
      - id: records
        type: f4
        repeat: eos
  u32_array:
    seq:
      - id: records
        type: u4
        repeat: eos
  grid_header_array:
    seq:
      - id: records
        type: grid_header
        repeat: eos
  grid_top_cell_array:
    seq:
      - id: records
        type: grid_top_cell
        repeat: eos
  grid_leaf_array:
    seq:
      - id: records
        type: grid_leaf
        repeat: eos
  bvh_header_array:
    seq:
      - id: records
        type: bvh_header
        repeat: eos
  bvh_node_array:
    seq:
      - id: records
        type: bvh_node
        repeat: eos

  # The records, field for field as the tables of schemas/ARCHIVE.md name them.
  hex:
    doc: eight vertex indices, VTK_HEXAHEDRON corner order
    seq:
      - id: vertices
        type: u4
        repeat: expr
        repeat-expr: 8
  cell_neighbours:
    doc: the cell across faces w = 0, w = 1, v = 0, v = 1, u = 0, u = 1, or 0xffffffff
    seq:
      - id: across
        type: u4
        repeat: expr
        repeat-expr: 6
  periodic_turn:
    doc: copy k's turn by k·2π/N about the axis, (cos, sin) rounded to f32, and the fold's reach
    seq:
      - id: cos_turn
        type: f4
      - id: sin_turn
        type: f4
      - id: reach
        type: u4
      - id: reserved
        type: u4
  cell_aabb:
    seq:
      - id: lo
        type: vec3f
      - id: hi
        type: vec3f
  cell_cyl_box:
    seq:
      - id: r_min
        type: f4
      - id: r_max
        type: f4
      - id: theta_min
        type: f4
      - id: theta_max
        type: f4
      - id: h_min
        type: f4
      - id: h_max
        type: f4
      - id: cell
        type: u4
      - id: flags
        type: u4
    instances:
      on_axis:
        value: (flags & 1) != 0
      crosses_seam:
        value: (flags & 2) != 0
      inverted:
        value: (flags & 4) != 0
      degenerate:
        value: (flags & 8) != 0
  grid_header:
    seq:
      - id: lo
        type: vec3f
      - id: space
        type: u4
        enum: structure_space
      - id: hi
        type: vec3f
      - id: top_cell_count
        type: u4
      - id: scale
        type: vec3f
      - id: leaf_count
        type: u4
      - id: res
        type: vec3u
      - id: ref_count
        type: u4
  grid_top_cell:
    seq:
      - id: leaf_offset
        type: u4
      - id: res
        type: vec3u
    instances:
      is_empty:
        value: res.x == 0 or res.y == 0 or res.z == 0
  grid_leaf:
    seq:
      - id: start
        type: u4
      - id: end
        type: u4
  bvh_header:
    seq:
      - id: space
        type: u4
        enum: structure_space
      - id: node_count
        type: u4
      - id: ref_count
        type: u4
      - id: depth
        type: u4
  bvh_node:
    seq:
      - id: lo
        type: vec3f
      - id: index
        type: u4
      - id: hi
        type: vec3f
      - id: count
        type: u4
    instances:
      is_leaf:
        value: count != 0
  boundary_surface:
    seq:
      - id: header
        type: boundary_surface_header
      - id: positions
        type: vec3f
        repeat: expr
        repeat-expr: header.vertex_count
      - id: mesh_vertex
        type: u4
        repeat: expr
        repeat-expr: header.vertex_count
      - id: triangles
        type: triangle
        repeat: expr
        repeat-expr: header.triangle_count
  boundary_surface_header:
    seq:
      - id: vertex_count
        type: u4
      - id: triangle_count
        type: u4
      - id: quad_count
        type: u4
      - id: reserved
        type: u4
  triangle:
    seq:
      - id: vertices
        type: u4
        repeat: expr
        repeat-expr: 3
enums:
  codec:
    0: none
    1: zstd
  element_type:
    0: invalid
    1: u8
    2: u32
    3: i32
    4: f32
    5: u64
    6: f64
    7: record
  section_kind:
    0x0001: metadata
    0x0010: positions
    0x0011: hexes
    0x0012: cell_neighbours
    0x0013: periodic_turns
    0x0014: position_residuals
    0x0015: double_cells
    0x0020: cell_aabbs
    0x0021: cell_cyl_boxes
    0x0030: field_values
    0x0031: field_names
    0x0032: field_tuples
    0x0033: field_tuple_names
    0x0100: cart_grid_header
    0x0101: cart_grid_top_cells
    0x0102: cart_grid_leaf_ranges
    0x0103: cart_grid_refs
    0x0110: cyl_grid_header
    0x0111: cyl_grid_top_cells
    0x0112: cyl_grid_leaf_ranges
    0x0113: cyl_grid_refs
    0x0120: cart_bvh_header
    0x0121: cart_bvh_nodes
    0x0122: cart_bvh_leaf_refs
    0x0130: cyl_bvh_header
    0x0131: cyl_bvh_nodes
    0x0132: cyl_bvh_leaf_refs
    0x0200: boundary_surface
    0x0300: bake_metadata
  structure_space:
    0: cartesian
    1: cylindrical
