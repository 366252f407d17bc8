// Built instead of design_mpi.cc when CMake finds no MPI.
#include "core/common/error.h"
#include "design/design_mpi.h"

namespace wedgeshift {

bool DesignMpiAvailable() { return false; }

int RunDesignMpi(const std::function<int(const DesignBatchRunner&, int)>&,
                 const std::function<std::unique_ptr<DesignModel>()>&, std::size_t) {
  throw InputError("this wedgeshift was built without MPI (install libopenmpi-dev and rebuild); "
                   "run the design without mpirun, with --jobs N");
}

}  // namespace wedgeshift
