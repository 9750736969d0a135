"""The model layer: the arm's data (:mod:`.arm`), model files and their loading
(:mod:`.loading`), the Dynamically Equivalent Manipulator (:mod:`.dem`), URDFs written
(:mod:`.urdf_write`) and read (:mod:`.urdf_read`), Pinocchio models
(:mod:`.pinocchio_models`) and random chains for tests and benchmarks (:mod:`.chains`).

Nothing here knows about planning.
"""
