# backends: the Bézier Guarding pipeline, generic over the backend concept.
