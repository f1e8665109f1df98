# Completion node (lidar_completion/CompletionNodelet, completion_node). Every key is validated at
# start: a bad value makes the node refuse to start with the reason. max_fidelity, max_mmd,
# compute_mmd and withhold_low_quality can also be changed while it runs (dynamic_reconfigure,
# cfg/Completion.cfg; both gate values in [1e-6, 1]).
model_path: ""              # NAME.pt or NAME.ts with NAME.yaml beside it (launch files set the shipped model)
bank_dir: ""                # folder of complete reference clouds for MMD; "" = no MMD
num_threads: 2              # libtorch threads (>= 1)
queue_size: 2               # input messages waiting for the worker; newest wins, drops are counted
target_frame: ""            # publish completions in this frame (tf2); "" = the input frame
tf_timeout: 0.1             # seconds to wait for the transform into target_frame (>= 0)
min_points: 1               # objects with fewer points are reported (too_few_points), not completed
max_points: 100000          # larger clouds are rejected (too_many_points): a segmentation error, not a car
max_fidelity: 0.005         # quality gate, canonical units: Fidelity above this flags low_quality
max_mmd: 0.01               # quality gate: MMD above this flags low_quality
compute_mmd: true           # exact MMD against bank_dir: 11-14 ms per object against 46-92 cars of 16,384 points, ~6.5 ms against 2,048-point cars (2 threads)
withhold_low_quality: false # true: flagged objects are not published on `completed` (still on completed_objects)
