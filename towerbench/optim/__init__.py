"""The solver machinery the planners share: the NLP builder (``nlp``), IPOPT's options and statuses (``ipopt``) and
the lazy-rounds loop (``lazy``). A contestant imports these, never another contestant."""
