#pragma once
// Part files: one block of a blocked extraction (isokit extract --block I/N --parts DIR), joined by
// merge into the file a single run writes. Any scheduler can run the blocks (a Slurm array, a
// Kubernetes job, a shell loop); a failed block is re-run alone.
//
// Layout: the line "isokit-part 1 <json bytes> <crc32 of the json, 8 hex>\n", the JSON header
// (block, blocks, cells [begin, end), vertices, triangles, params: the caller's canonical text of
// every parameter that changes the output, params_hash, vertex_crc32, index_crc32), then
// `vertices` records of 24 bytes (x y z nx ny nz, float32 little-endian, as binary PLY) and
// `triangles` of 12 bytes (three uint32 little-endian indices, relative to the block's first vertex).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "isokit/stream/stream_extract.hpp"

namespace isokit {

struct PartHeader {
    std::size_t block = 0, blocks = 0;
    ZRange cells;
    std::uint64_t vertices = 0, triangles = 0;
    std::string params;
    std::uint64_t params_hash = 0;  // FNV-1a 64 of params
    std::uint32_t vertex_crc = 0, index_crc = 0;
};

// "part-00003-of-00017.isopart": block 3 of 17.
std::string part_file_name(std::size_t block, std::size_t blocks);

// FNV-1a 64-bit hash of `text`.
std::uint64_t params_hash(const std::string& text);

// Writes one block's slabs as a part file (atomically). `header` gives block, blocks, cells and
// params; counts and checksums are filled in.
class PartSink : public SlabSink {
public:
    PartSink(std::string path, PartHeader header);
    ~PartSink() override;
    void begin(std::uint64_t vertices, std::uint64_t triangles) override;
    void slab(const TriangleMesh& mesh, std::uint64_t base_vertex, std::uint64_t base_triangle) override;
    void finish() override;

private:
    struct File;
    std::string path_;
    PartHeader header_;
    std::unique_ptr<File> file_;
};

// The header of a part file; Error naming the file when it is not one, is truncated or altered.
PartHeader read_part_header(const std::string& path);

struct MergePlan {
    std::vector<std::string> files;  // in block order
    std::vector<PartHeader> headers;
    std::uint64_t vertices = 0, triangles = 0;
};

// The part files of `dir` (*.isopart), checked as a set before anything is written: Error naming
// the part for a missing block, a duplicated one, parts of other parameters or another block count,
// cell ranges that do not tile the volume, and a size that does not match the header.
MergePlan plan_merge(const std::string& dir);

// Streams every part into `sink` (begin, then each part's vertices and triangles in bounded chunks,
// indices shifted by the exclusive scan of the vertex counts, then finish). Each part's checksums
// are checked as it is read; a mismatch throws Error naming the part before the sink finishes.
void merge_parts(const MergePlan& plan, SlabSink& sink);

}  // namespace isokit
