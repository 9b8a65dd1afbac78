openapi: 3.0.3
info:
  title: brisance job service
  version: 0.1.0
  description: |
    Submit beam-lattice DEM jobs (schemas/job.schema.json), watch them, fetch their results
    (schemas/result.schema.json) and query stored fit parameters. Started with
    `brisance serve --db FILE`. Lengths in mm, times in µs, pressures in MPa.
    When the service runs with a token (--token-file), every request needs
    `Authorization: Bearer <token>` (or HTTP Basic with the token as password, for browsers).
    Every error answers with the Error object below. Besides the answers listed per route, any
    request may get 400 (malformed HTTP), 405 with Allow (known path, other method), 408 (headers
    or body slower than --header-timeout / --body-timeout), 413 (body over --max-body, counted
    as it arrives), 431 (headers over 16 KiB) or 503 with Retry-After (--max-connections open,
    or every handler busy). HEAD is answered for every GET route. docs/service.md lists the
    limits.
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
  - basic: []
paths:
  /healthz:
    get:
      summary: Liveness and store check
      responses:
        '200':
          description: The service answers and its database is readable.
          content:
            application/json:
              schema:
                type: object
                properties:
                  status: {type: string, enum: [ok]}
                  schema_version: {type: integer}
                  queued: {type: integer}
                  running_here: {type: integer}
        '503': {$ref: '#/components/responses/Error'}
  /metrics:
    get:
      summary: Prometheus metrics
      description: |
        brisance_jobs{state}, brisance_queue_length, brisance_queue_capacity,
        brisance_workers_busy, brisance_job_run_seconds_total, brisance_particle_steps_total,
        brisance_results_total, brisance_http_responses_total{class},
        brisance_http_connections_open, brisance_http_connections_total,
        brisance_http_connections_refused_total, brisance_http_header_timeouts_total,
        brisance_http_body_timeouts_total, brisance_http_bodies_too_large_total,
        brisance_http_malformed_requests_total, brisance_http_busy_total.
      responses:
        '200':
          description: Prometheus text exposition format 0.0.4.
          content:
            text/plain: {schema: {type: string}}
  /v1/jobs:
    post:
      summary: Submit a job
      parameters:
        - name: Idempotency-Key
          in: header
          required: false
          description: Submitting again with the same key returns the same job (200) instead of a new one; the same key with a different job is 409.
          schema: {type: string, minLength: 1, maxLength: 200}
      requestBody:
        required: true
        description: A job document (schemas/job.schema.json) as strict JSON (valid UTF-8, no duplicate keys, numbers within a double); unknown fields are errors. Bodies over --max-body (default 1 MiB) get 413. Jobs beyond the per-job budget (--max-particles, --max-particle-steps, --max-job-memory, --max-replicas) get 400 with the estimate.
        content:
          application/json:
            schema: {type: object}
      responses:
        '202':
          description: Queued.
          headers:
            Location: {description: 'the job, /v1/jobs/{id}', schema: {type: string}}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobAck'}
        '200':
          description: An earlier job with the same Idempotency-Key.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobAck'}
        '400': {$ref: '#/components/responses/Error'}
        '401': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
        '413': {$ref: '#/components/responses/Error'}
        '415': {$ref: '#/components/responses/Error'}
        '503': {$ref: '#/components/responses/Error'}
    get:
      summary: List jobs, oldest first, a page at a time
      parameters:
        - {name: state, in: query, schema: {$ref: '#/components/schemas/State'}}
        - {name: after, in: query, description: Only jobs with a larger id (the `next` link sets it)., schema: {type: integer, minimum: 0}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 100}}
      responses:
        '200':
          description: A page of jobs; `next` is the link to the following page or null.
          content:
            application/json:
              schema:
                type: object
                properties:
                  jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}
                  next: {type: string, nullable: true}
        '400': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: Job status (or the HTML page with Accept text/html)
      responses:
        '200':
          description: State, progress, simulated µs, ETA, timings, error reason.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
            text/html:
              schema: {type: string}
        '404': {$ref: '#/components/responses/Error'}
    delete:
      summary: Cancel
      description: A queued job is cancelled at once; a running job stops at its next check (poll until state is cancelled).
      responses:
        '202':
          description: Cancelled, or cancel requested.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}/page:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: HTML page with state, progress and the n(s)/MPF plot
      responses:
        '200':
          description: A self-contained page that refreshes itself until the job finishes.
          content:
            text/html: {schema: {type: string}}
        '404': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}/result:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: The result document of a succeeded job
      responses:
        '200':
          description: schemas/result.schema.json (fragments.n_s, fragments.mpf, fit, regions, energy, timing, provenance).
          content:
            application/json:
              schema: {type: object}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}/fsd.csv:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: Fragment size distribution n(s) as CSV (columns s,n)
      responses:
        '200':
          description: One row per fragment size class.
          content:
            text/csv: {schema: {type: string}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}/mpf.csv:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: Mass passing fraction MPF(x) as CSV (columns x_mm,fraction)
      responses:
        '200':
          description: One row per sieve size.
          content:
            text/csv: {schema: {type: string}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
  /v1/jobs/{id}/plot.svg:
    parameters:
      - $ref: '#/components/parameters/id'
    get:
      summary: n(s) and MPF plot with the fitted law
      responses:
        '200':
          description: SVG image.
          content:
            image/svg+xml: {schema: {type: string}}
        '404': {$ref: '#/components/responses/Error'}
        '409': {$ref: '#/components/responses/Error'}
  /v1/results:
    get:
      summary: Query stored results by fit parameters and job fields
      description: |
        Filters: equality on scene, name, fit, spec_hash, seed, id, fragment_count; ranges with
        min_X / max_X on any numeric column (alpha, beta, s_f, s_i, s_b, r2,
        largest_mass_fraction, particle_steps_per_s, wall_s, seed, fragment_count, created).
        Ordering: order=COLUMN, with a leading '-' for descending; rows without the column
        (e.g. no fit) come last. Unknown parameters, non-numbers and text with SQL
        meta-characters are 400. Example: /v1/results?scene=box&min_alpha=1.2&order=alpha&limit=20
      parameters:
        - {name: scene, in: query, schema: {type: string}}
        - {name: name, in: query, schema: {type: string}}
        - {name: fit, in: query, schema: {type: string, enum: [eq3_1, eq3_2]}}
        - {name: min_alpha, in: query, schema: {type: number}}
        - {name: max_alpha, in: query, schema: {type: number}}
        - {name: order, in: query, schema: {type: string, example: -alpha}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 100}}
        - {name: offset, in: query, schema: {type: integer, minimum: 0, default: 0}}
      responses:
        '200':
          description: Matching rows (the queryable columns; the full document is at links.result of the job).
          content:
            application/json:
              schema:
                type: object
                properties:
                  results: {type: array, items: {$ref: '#/components/schemas/ResultRow'}}
                  limit: {type: integer}
                  offset: {type: integer}
        '400': {$ref: '#/components/responses/Error'}
  /v1/fits:
    post:
      summary: Fit uploaded data now (not queued)
      description: A sieving table (text/csv, columns mesh_mm,mpf_percent) or an n(s) table (application/json {"n_s":[[s,n],...]}), at most --max-fit-rows rows (400 too_many_rows). Each fit runs in a child process, at most --max-fits at once (503 + Retry-After beyond).
      parameters:
        - {name: kind, in: query, description: Overrides the Content-Type guess., schema: {type: string, enum: [sieve, ns]}}
        - {name: fine, in: query, description: 'Fine region window LO:HI (mm; in s for n(s) input).', schema: {type: string, example: '0.04:0.5'}}
        - {name: inter, in: query, description: 'Intermediate region window LO:HI.', schema: {type: string}}
        - {name: regions, in: query, description: '1 (one power law), 2 (fine and intermediate; default), 3 (also the boulders); as brisance fit --regions.', schema: {type: integer, enum: [1, 2, 3]}}
        - {name: table_e, in: query, description: 'Sieving tables only: where an automatic break may end the fine region first, LO:HI in mm (default 0.25:2, the thesis''s Table E range), or none.', schema: {type: string, example: '0.25:2'}}
        - {name: drop_row, in: query, description: 'Sieving tables only: leave out the row with this mesh (mm); repeat the parameter for several rows; echoed in sieve.dropped_rows.', style: form, explode: true, schema: {type: array, items: {type: number, exclusiveMinimum: true, minimum: 0}}}
        - {name: x_min_mm, in: query, description: 'Sieving tables only: smallest mesh to use (smaller meshes dropped).', schema: {type: number, exclusiveMinimum: true, minimum: 0}}
        - {name: fit, in: query, schema: {type: string, enum: [auto, eq3_1, eq3_2, none]}}
      requestBody:
        required: true
        content:
          text/csv: {schema: {type: string}}
          application/json:
            schema:
              type: object
              properties:
                n_s: {type: array, items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}}
      responses:
        '200':
          description: The `fit` and `regions` objects (DESIGN §7), as `brisance fit --json` prints them.
          content:
            application/json:
              schema: {type: object}
        '400': {$ref: '#/components/responses/Error'}
        '415': {$ref: '#/components/responses/Error'}
        '422':
          description: The fit ran longer than --fit-timeout (fit_too_long) or needed more memory than allowed (fit_too_large).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Error'}
        '503': {$ref: '#/components/responses/Error'}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
    basic: {type: http, scheme: basic, description: 'any user name, the token as password'}
  parameters:
    id:
      name: id
      in: path
      required: true
      schema: {type: integer, minimum: 1}
  responses:
    Error:
      description: An error.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
  schemas:
    Error:
      type: object
      required: [error, pointer, message]
      properties:
        error: {type: string, description: 'machine-readable code, e.g. invalid_job, malformed_json, too_many_particles, queue_full, not_found, payload_too_large'}
        pointer: {type: string, description: JSON pointer into the job (or the parameter/header name) that is wrong; empty when not about one field}
        message: {type: string, description: What is wrong, with the value and what is allowed}
    State:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]
    Links:
      type: object
      properties:
        self: {type: string}
        result: {type: string}
        fsd_csv: {type: string}
        mpf_csv: {type: string}
        plot_svg: {type: string}
        page: {type: string}
    JobAck:
      type: object
      properties:
        id: {type: integer}
        state: {$ref: '#/components/schemas/State'}
        links: {$ref: '#/components/schemas/Links'}
    Job:
      type: object
      properties:
        id: {type: integer}
        name: {type: string}
        scene: {type: string}
        state: {$ref: '#/components/schemas/State'}
        progress: {type: number, minimum: 0, maximum: 1}
        simulated_us: {type: number}
        t_end_us: {type: number, nullable: true}
        eta_s: {type: number, nullable: true}
        particle_steps_per_s: {type: number, nullable: true}
        attempts: {type: integer, description: "Runs started. A run the service stopped or lost by dying is given back, except an in-process (--executor thread) run; after 3 of those the job fails"}
        executor: {type: string, enum: [thread, local, slurm], description: Where the latest run ran (absent before the first run)}
        executor_ref: {type: string, description: "The executor's handle of that run: the Slurm job id under --executor slurm"}
        cancel_requested: {type: boolean}
        error: {type: string, nullable: true}
        spec_hash: {type: string}
        idempotency_key: {type: string}
        created_at: {type: string, format: date-time}
        started_at: {type: string, format: date-time, nullable: true}
        finished_at: {type: string, format: date-time, nullable: true}
        timings:
          type: object
          properties:
            queued_s: {type: number}
            run_s: {type: number, nullable: true}
        links: {$ref: '#/components/schemas/Links'}
    ResultRow:
      type: object
      properties:
        job_id: {type: integer}
        scene_kind: {type: string}
        job_name: {type: string}
        seed: {type: integer, nullable: true}
        spec_hash: {type: string}
        fit_selected: {type: string, nullable: true}
        fragment_count: {type: integer, nullable: true}
        largest_mass_fraction: {type: number, nullable: true}
        alpha: {type: number, nullable: true}
        alpha_err: {type: number, nullable: true}
        beta: {type: number, nullable: true}
        beta_err: {type: number, nullable: true}
        s_f: {type: number, nullable: true}
        s_f_err: {type: number, nullable: true}
        s_i: {type: number, nullable: true}
        s_i_err: {type: number, nullable: true}
        s_b: {type: number, nullable: true}
        s_b_err: {type: number, nullable: true}
        r2: {type: number, nullable: true}
        aicc: {type: number, nullable: true}
        wall_s: {type: number, nullable: true}
        steps: {type: integer, nullable: true}
        particle_steps_per_s: {type: number, nullable: true}
        created_at: {type: number, description: Unix time in seconds}
