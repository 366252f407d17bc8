// Built instead of mpi_runner.cc when CMake finds no MPI.
#include "core/common/error.h"
#include "studies/mpi_runner.h"

namespace wedgeshift {

bool MpiAvailable() { return false; }

int RunStudyMpi(const StudyOptions&) {
  throw InputError("this wedgeshift was built without MPI (install libopenmpi-dev and rebuild); "
                   "run the study without mpirun, with --jobs N");
}

}  // namespace wedgeshift
