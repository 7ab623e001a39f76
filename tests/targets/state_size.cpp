// Static state an integrator allocates, measured on the target by tests/targets/budgets.py.
// Never linked into anything: budgets.py compiles this unit with the flags and include
// directories of lfe_hal (taken from compile_commands.json) and reads the sizes of the arrays
// below back from the object file's symbol table (`<prefix>nm -S`). The size of each array is
// the figure; nothing has to run on the target.
//
//   lfe_budget_compensator_size   sizeof(lfe::Compensator)       `static lfe::Compensator comp;`
//   lfe_budget_runner_size        sizeof(lfe::hal::CycleRunner)  `static lfe::hal::CycleRunner runner(...);`
//   lfe_budget_cycle_output_size  sizeof(lfe::CycleOutput)       the caller's `lfe::CycleOutput out;`
//   lfe_budget_table_service_size sizeof(lfe::TableService)      `static lfe::TableService tables;` (uplink)
//   lfe_budget_table_store_size   sizeof(lfe::hal::TableStore)   `static lfe::hal::TableStore store(nv);`
//   lfe_budget_*_align            alignof of the same types
#include "compensator/compensator.hpp"
#include "runner/cycle_runner.hpp"
#include "store/table_store.hpp"
#include "uplink/table_service.hpp"

// extern "C": plain, target-independent symbol names; definitions with external linkage are
// always emitted (in .bss), whatever the optimisation level.
extern "C" {
extern char lfe_budget_compensator_size[sizeof(lfe::Compensator)];
extern char lfe_budget_runner_size[sizeof(lfe::hal::CycleRunner)];
extern char lfe_budget_cycle_output_size[sizeof(lfe::CycleOutput)];
extern char lfe_budget_table_service_size[sizeof(lfe::TableService)];
extern char lfe_budget_table_store_size[sizeof(lfe::hal::TableStore)];
extern char lfe_budget_compensator_align[alignof(lfe::Compensator)];
extern char lfe_budget_runner_align[alignof(lfe::hal::CycleRunner)];
extern char lfe_budget_cycle_output_align[alignof(lfe::CycleOutput)];

char lfe_budget_compensator_size[sizeof(lfe::Compensator)];
char lfe_budget_runner_size[sizeof(lfe::hal::CycleRunner)];
char lfe_budget_cycle_output_size[sizeof(lfe::CycleOutput)];
char lfe_budget_table_service_size[sizeof(lfe::TableService)];
char lfe_budget_table_store_size[sizeof(lfe::hal::TableStore)];
char lfe_budget_compensator_align[alignof(lfe::Compensator)];
char lfe_budget_runner_align[alignof(lfe::hal::CycleRunner)];
char lfe_budget_cycle_output_align[alignof(lfe::CycleOutput)];
}
