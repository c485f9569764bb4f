meta:
  id: cylacc
  title: cylacc archive (container), version 1.0
  file-extension: cylacc
  endian: le
  license: CC0-1.0
doc: |
  The .cylacc container: a 256-byte header, a table of section entries at offset 256, and
  sections on 4096-byte boundaries, described here as raw bytes. schemas/ARCHIVE.md is the
  specification; rules a parser cannot express (checksums, overlaps, padding, kind registry)
  are checked by cylacc-validate.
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
  section_entry:
    seq:
      - id: kind
        type: u4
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
