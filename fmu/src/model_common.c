/* Shared by every model: start values from the generated variable table. */
#include "model.h"

void model_apply_starts(Model *m) {
    int i;
    for (i = 0; i < MODEL_NVARS; i++) {
        const VarInfo *v = &MODEL_VARS[i];
        switch (v->kind) {
        case V_PARAM: m->p[v->index] = v->start; break;
        case V_INPUT: m->u[v->index] = v->start; break;
        case V_AUX: m->aux[v->index] = v->start; break;
        case V_FLAG: m->flags[v->index] = v->start != 0.0; break;
        case V_PFLAG: m->p[v->index] = v->start != 0.0 ? 1.0 : 0.0; break;
        default: break;
        }
    }
}
