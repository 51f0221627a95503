// Finding a model on disk: a directory, a Hugging Face repo id in the standard cache, or $ANICLIPART_MODEL.
#pragma once

#include <string>
#include <vector>

namespace aniclipart::models {

/// Where a model was found.
struct ResolvedModel {
  std::string root;                   ///< the model directory (pipeline folder or single model folder)
  bool is_pipeline = false;           ///< root holds model_index.json (diffusers layout with components)
  std::string how;                    ///< "directory", "$ANICLIPART_MODEL", "Hugging Face cache ..."
  std::vector<std::string> searched;  ///< every place that was looked at, in order
};

/// Resolves `spec` in this order:
///  1. empty `spec` → $ANICLIPART_MODEL (then resolved like a non-empty spec);
///  2. an existing directory;
///  3. a Hugging Face repo id "org/name" (optionally "org/name@revision") in the hub cache:
///     $HF_HUB_CACHE, else $HF_HOME/hub, else $XDG_CACHE_HOME/huggingface/hub, else ~/.cache/huggingface/hub;
///     the folder models--org--name/snapshots/<rev>, <rev> from refs/<revision or main> (or the only snapshot).
/// The directory must hold model_index.json or config.json. Throws Error(BadInput) saying where it looked.
ResolvedModel resolve_model(const std::string& spec);

/// The directory of `component` ("text_encoder", "unet", "tokenizer", ...): root/<component> for a pipeline
/// folder (or when that subdirectory exists), else root itself (a single model folder).
std::string component_dir(const ResolvedModel& model, const std::string& component);

/// Checks that `dir` holds every file in `required`; each entry may list alternatives separated by '|'
/// ("model.safetensors|model.fp16.safetensors|model.safetensors.index.json"). Throws one Error(BadInput)
/// naming `dir`, `what` and every missing file.
void require_files(const std::string& dir, const std::vector<std::string>& required, const std::string& what);

}  // namespace aniclipart::models
