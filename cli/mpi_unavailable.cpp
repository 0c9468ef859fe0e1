// extract --mpi in a build without ISOKIT_MPI: refused as bad usage, saying how to get it.
#include "stream_cli.hpp"

namespace isokit::cli {

void run_mpi_extract(const StreamExtractRequest&) {
    throw CLI::ValidationError("--mpi",
                               "this isokit was built without MPI; configure with -DISOKIT_MPI=ON (needs "
                               "Debian's libopenmpi-dev and openmpi-bin) and run it under mpirun");
}

}  // namespace isokit::cli
