// extract --mpi: this process is one rank of `mpirun -np N isokit extract VOLUME --mpi -o OUT`.
// Maps the options to mpi_extract_ply (binary PLY, written by every rank) or
// mpi_extract_gather (other formats, written by rank 0); rank 0 reports. A failure is reported once, by the
// rank that met it (prefixed "rank R of N"); the others exit 1 quietly.
#include <mpi.h>

#include <exception>

#include "isokit/metrics/timer.hpp"
#include "isokit/mpi/mpi_extract.hpp"
#include "isokit/stream/slab_plan.hpp"
#include "report.hpp"
#include "stream_cli.hpp"

namespace isokit::cli {

namespace {

// MPI_Init .. MPI_Finalize around one run. Only this thread calls MPI; TBB's workers do not.
class MpiSession {
public:
    MpiSession() {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
    ~MpiSession() { MPI_Finalize(); }
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    std::string where() const {
        return size > 1 ? "rank " + std::to_string(rank) + " of " + std::to_string(size) + ": " : std::string();
    }
    int rank = 0, size = 1;
};

}  // namespace

void run_mpi_extract(const StreamExtractRequest& r) {
    const MpiSession mpi;
    const Timer total;
    OutputOptions shown = r.report;
    if (mpi.rank != 0) shown.quiet = true;
    Progress progress(shown);
    // The same options and file on every rank: the preparation fails everywhere or nowhere, but a
    // rank that fails alone (a file system of its own) must not leave the others waiting.
    StreamSetup s;
    std::exception_ptr failed;
    try {
        s = prepare_stream(r, progress);
    } catch (...) {
        failed = std::current_exception();
    }
    int root_failed = mpi.rank == 0 && failed ? 1 : 0;
    MPI_Bcast(&root_failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (!all_ranks_ok(MPI_COMM_WORLD, !failed)) {
        if (mpi.rank == 0 || (failed && !root_failed)) std::rethrow_exception(failed);
        throw CLI::RuntimeError(1);  // rank 0 has said what is wrong
    }

    MpiStats st;
    progress.stage(std::string(s.job.points ? "dividing" : "marching") + " cubes on " + std::to_string(mpi.size) +
                   " ranks, " + s.chosen.filter.name);
    const std::string& path = r.output.output;
    try {
        if (s.exp.format == ExportFormat::ply && !s.exp.ascii) {
            st = mpi_extract_ply(MPI_COMM_WORLD, *s.source, s.job, path, s.exp, s.options);
        } else {
            // glTF/GLB, Draco, meshopt, OBJ, ASCII PLY: the whole mesh, gathered on rank 0.
            TriangleMesh mesh;
            st = mpi_extract_gather(MPI_COMM_WORLD, *s.source, s.job, mesh, s.options);
            std::exception_ptr unwritten;
            if (mpi.rank == 0) {
                progress.stage("writing " + path);
                try {
                    write_whole_output(path, std::move(mesh), s.exp, s.params, s.iso);
                } catch (...) {
                    unwritten = std::current_exception();
                }
            }
            int written = unwritten ? 0 : 1;
            MPI_Bcast(&written, 1, MPI_INT, 0, MPI_COMM_WORLD);
            if (unwritten) std::rethrow_exception(unwritten);
            if (!written) throw PeerFailure();
        }
    } catch (const PeerFailure&) {
        throw CLI::RuntimeError(1);
    } catch (const Error& e) {
        throw Error(mpi.where() + e.what());
    }
    progress.finish();
    if (mpi.rank != 0) return;
    const std::string mode = "mpi, " + std::to_string(mpi.size) + " ranks";
    if (r.report.json) {
        nlohmann::json j = stream_json(r, s, st.total, "mpi", r.output.output, st.peak_bytes);
        j["total_seconds"] = total.seconds();
        j["ranks"] = mpi.size;
        j["collective_writes"] = st.collective_writes;
        print_json(j);
        return;
    }
    print_stream_fields(s, st.total, "output", r.output.output, mode, st.peak_bytes);
}

}  // namespace isokit::cli
