openapi: 3.0.3
info:
  title: demcal job server
  version: 0.1.0
  description: |
    DEM calibration runs (genesis, UCS, biaxial, Brazilian, static calibration, wave, sweep, calibrate) as jobs, in the shape of
    OGC API - Processes - Part 1: Core (1.0). Every execution is asynchronous: POST
    /processes/{processID}/execution answers 201 with a Location header and a statusInfo
    document; follow /jobs/{jobId} until the status is final, then read /jobs/{jobId}/results.

    Conformance: core, ogc-process-description, json, oas30, job-list, dismiss. demcal's own
    extensions carry the prefix `dem:` (attempt counts, parent/child links of sweeps and
    calibrations, partial results, limits).

    Errors are RFC 9457 `application/problem+json` documents with a field-level `errors` list
    (`pointer` is a JSON pointer into the request body). When the server runs with a bearer
    token (`--token` or DEMCAL_TOKEN) every path except /healthz requires
    `Authorization: Bearer <token>`.

    Limits: request bodies are capped (`--max-body`, default 262144 bytes; a larger
    Content-Length is refused with 413 before the body is read), JSON nesting depth is capped at
    64, request headers at 8 KiB (431) and must arrive within the header deadline (10 s), and a
    job's size (particles x steps, io::estimate_cost) is capped by `--max-cost` (422).

    Web view and exports: a browser opening `/` gets the jobs page, `/jobs/{jobId}/view` a
    job's figures (HTML pages whose scripts and styles come from `/web/`, embedded in the
    server; a strict Content-Security-Policy, nothing loaded from elsewhere). A page takes the
    token as `?token=` too (a browser cannot send a header when it navigates; the page moves it
    out of the address bar and sends it as a bearer header on its API calls); without it the
    page answers 401 with a login form. Results come as CSV (`?f=csv` or `Accept: text/csv`,
    `part=`), particle snapshots as VTK PolyData for ParaView (`particles.vtp`, `.pvd`).
    Responses of 1 KiB and more are gzip-compressed when the request's Accept-Encoding allows.
  license:
    name: see the repository
servers:
  - url: http://127.0.0.1:8080
    description: the default local server
security:
  - {}
  - bearerAuth: []
tags:
  - name: service
  - name: processes
  - name: jobs
paths:
  /:
    get:
      tags: [service]
      summary: Landing page
      operationId: getLandingPage
      responses:
        '200':
          description: Links to the API definition, conformance, processes and jobs.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/LandingPage'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
      description: |
        With `Accept: text/html` first (a browser), the jobs page of the web view instead: every
        job with its status and live progress, key inputs and results, duration and labels,
        children under their parent. The page takes the token as `?token=` (see the top).
  /conformance:
    get:
      tags: [service]
      summary: Conformance classes implemented
      operationId: getConformance
      responses:
        '200':
          description: The conformance class URIs.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ConfClasses'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /api:
    get:
      tags: [service]
      summary: This API definition
      operationId: getApi
      responses:
        '200':
          description: The OpenAPI document (this file).
          content:
            application/vnd.oai.openapi;version=3.0:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /healthz:
    get:
      tags: [service]
      summary: Liveness
      description: Answers 200 while the process serves requests. Never requires a token.
      operationId: getHealth
      security: []
      responses:
        '200':
          description: The server is up.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /processes:
    get:
      tags: [processes]
      summary: The processes (scene kinds) this server runs
      operationId: getProcesses
      responses:
        '200':
          description: custom, genesis, ucs, biaxial, brazilian, calibrate_static, wave, sweep, calibrate and wave_knobs.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ProcessList'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /processes/{processID}:
    parameters:
      - $ref: '#/components/parameters/processID'
    get:
      tags: [processes]
      summary: Describe a process
      description: |
        Every input of the scene, from the same descriptor table that validates it: a JSON
        Schema fragment (`type`, `minimum`/`maximum` with `exclusiveMinimum`/`exclusiveMaximum`,
        `enum`, `items`, `default`), `minOccurs` (1 = required), a one-line `description` and the
        SI unit in `dem:unit`. Every described input is accepted; any other key is refused (422,
        with a "did you mean" for a typo). The output is the scene's result document, and
        `dem:limits` states the server's caps.
      operationId: getProcessDescription
      responses:
        '200':
          description: The process description.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Process'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /processes/{processID}/execution:
    parameters:
      - $ref: '#/components/parameters/processID'
    post:
      tags: [processes]
      summary: Execute a process (always asynchronous)
      description: |
        Creates a job. The body's `inputs` object is the scene's parameters, validated by the
        scene (unknown keys, types and ranges are 422 with a pointer under `/inputs`). A sweep or
        calibration becomes a parent job whose children are ordinary jobs on the same worker
        pool (their statusInfo links `up` to the parent).
      operationId: execute
      parameters:
        - name: Prefer
          in: header
          required: false
          description: '`respond-async` is honoured (and echoed in Preference-Applied); every execution is async.'
          schema: {type: string}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/ExecuteRequest'}
            example:
              inputs:
                model: linear
                contact: {emod: 1.0e8, kratio: 1, fric: 0, dp_nratio: 0.1}
                disks:
                  - {x: 0, y: 0, radius: 0.01, density: 2500, vx: 1}
                  - {x: 0.025, y: 0, radius: 0.01, density: 2500, vx: -1}
                steps: 2000
                record: {interval: 100}
      responses:
        '201':
          description: The job was created and queued.
          headers:
            Location:
              description: /jobs/{jobId}
              schema: {type: string}
            Preference-Applied:
              description: respond-async, when the request asked for it.
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/StatusInfo'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
        '413': {$ref: '#/components/responses/PayloadTooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '431': {$ref: '#/components/responses/HeaderTooLarge'}
        '503': {$ref: '#/components/responses/ServiceUnavailable'}
  /jobs:
    get:
      tags: [jobs]
      summary: List jobs, newest first
      operationId: getJobs
      parameters:
        - $ref: '#/components/parameters/status'
        - $ref: '#/components/parameters/processIDQuery'
        - $ref: '#/components/parameters/parent'
        - $ref: '#/components/parameters/limit'
        - $ref: '#/components/parameters/cursor'
      responses:
        '200':
          description: One page of jobs; a `next` link when more follow.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobList'}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
  /jobs/{jobId}:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: A job's status
      operationId: getStatus
      responses:
        '200':
          description: The statusInfo document.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/StatusInfo'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
    delete:
      tags: [jobs]
      summary: Dismiss a job
      description: |
        An accepted or running job becomes `dismissed`, with every unfinished child of a sweep
        or calibration; running processes get SIGTERM at once (SIGKILL after a grace period), so
        the work stops within about a second. A finished job is removed (with its children and
        results) and no longer reachable. A finished child of a running parent cannot be
        removed (409): dismiss the parent.
      operationId: dismiss
      responses:
        '200':
          description: The job's statusInfo with status `dismissed`.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/StatusInfo'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /jobs/{jobId}/results:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: A job's results
      description: |
        The result document of a successful job: exactly the JSON `demcal-run` prints for the
        same job. Before the end: 404 result-not-ready, except `?partial=true` on a running sweep
        or calibration, which returns the results so far (header `Demcal-Partial: true`). A
        failed job answers with a problem document carrying the run's message (422 when the
        runner rejected the inputs, 500 otherwise); a dismissed job answers 410, except a
        dismissed sweep or calibration whose children had finished some runs: it answers 200 with
        the partial result (its rows or history so far) plus `"status": "cancelled"` and
        `"partial": true` (header `Demcal-Partial: true`).

        CSV (`?f=csv`, or `Accept: text/csv` before application/json): one tabular part of the
        result as RFC 4180 CSV with a header row — `part=` names it (list them with
        /jobs/{jobId}/results/parts; default the first): a UCS's `curve`, a wave's `gauges`
        (a `time_s` column, then `<gauge>.v_long_m_s` / `.v_trans_m_s`), `gauges_summary` and
        `pairs`, a sweep's `rows`, a calibration's `history`, each snapshot's
        `particles_<label>` and `bonds_<label>`, and `summary` (the top-level numbers). 404
        no-such-part names the parts there are.
      operationId: getResult
      parameters:
        - $ref: '#/components/parameters/partial'
        - name: f
          in: query
          required: false
          description: '`json` (default) or `csv`.'
          schema: {type: string, enum: [json, csv]}
        - name: part
          in: query
          required: false
          description: With CSV, the tabular part (default the first of /results/parts).
          schema: {type: string}
      responses:
        '200':
          description: The result document (or one part as CSV).
          headers:
            Demcal-Partial:
              description: '`true` when this is a partial result of a running (or dismissed) composite job.'
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Result'}
            text/csv:
              schema: {type: string}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
        '410': {$ref: '#/components/responses/Gone'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '500': {$ref: '#/components/responses/ServerError'}
  /jobs/{jobId}/results/parts:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: The tabular parts of a job's result (for CSV)
      operationId: getResultParts
      parameters:
        - $ref: '#/components/parameters/partial'
      responses:
        '200':
          description: The part names, the default first, with a CSV link each.
          content:
            application/json:
              schema:
                type: object
                required: [parts, default]
                properties:
                  parts: {type: array, items: {type: string}}
                  default: {type: string}
                  links: {type: array, items: {$ref: '#/components/schemas/Link'}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '410': {$ref: '#/components/responses/Gone'}
  /jobs/{jobId}/particles.vtp:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: A particle snapshot as VTK XML PolyData (ParaView)
      description: |
        The disks of one snapshot as points (point data `radius` [m], `velocity` [m/s],
        `displacement` [m], `contact_force` [N]: the sum of |F| over the disk's contacts), one
        vertex cell per disk, and every bond that is or was bonded as a line (cell data
        `bond_state`: 1 broken in tension, 2 broken in shear, 3 intact; `broken` 0/1). Genesis
        results hold the specimen (`specimen`), a UCS `peak` and `end`, a wave run one snapshot
        per `snapshot_times` entry (`t1`, `t2`, ...). Default: the last snapshot.
      operationId: getParticlesVtp
      parameters:
        - name: snapshot
          in: query
          required: false
          description: The snapshot's label.
          schema: {type: string}
      responses:
        '200':
          description: The .vtp document (ASCII).
          content:
            application/xml:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '410': {$ref: '#/components/responses/Gone'}
  /jobs/{jobId}/particles.pvd:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: The snapshots as a ParaView time series (.pvd)
      description: |
        A ParaView collection listing `<label>.vtp` per snapshot with its time [s] (a wave's:
        since the pulse started). Save each particles.vtp?snapshot=<label> under that name beside
        it, or use `demcal export ID --vtk DIR`, which writes all of them.
      operationId: getParticlesPvd
      responses:
        '200':
          description: The .pvd document.
          content:
            application/xml:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
  /jobs/{jobId}/view:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [service]
      summary: A job's page in the web view (HTML)
      description: |
        The figures of the job's process drawn from its own result: UCS stress-strain and
        lateral strain with the peak, the specimen with its cracks; wave gauge histories
        L1...L7 and S1...S6 with the arrival picks and eta per gauge pair; sweep eta(beta_n) for
        both measures with the paper's Eq. 2.13 and 3.6 curves and the consistency (live while
        it runs); calibration iterations; the genesis specimen coloured by radius or contact
        force with its bonds. Takes the token as `?token=` or a bearer header.
      operationId: getJobView
      parameters:
        - name: token
          in: query
          required: false
          description: The server's token, for a browser's navigation (see the top).
          schema: {type: string}
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '401':
          description: No valid token; a login form.
          content:
            text/html:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
  /dem/job-table:
    get:
      tags: [jobs]
      summary: Every job with its inputs and key results (the jobs page's data)
      description: |
        Newest first, up to the list limit: each job's statusInfo plus `dem:inputs` (as
        submitted) and `dem:keyResults` (the result's numbers and strings, one level of nesting
        flattened as `a.b`; a running composite's partial result; `dem:warnings` counts its
        warnings).
      operationId: getJobTable
      responses:
        '200':
          description: The table.
          content:
            application/json:
              schema:
                type: object
                required: [jobs]
                properties:
                  jobs: {type: array, items: {type: object}}
                  numberReturned: {type: integer}
                  truncated: {type: boolean}
        '401': {$ref: '#/components/responses/Unauthorized'}
  /web/{file}:
    parameters:
      - name: file
        in: path
        required: true
        schema: {type: string}
    get:
      tags: [service]
      summary: The web view's scripts and styles (public; embedded in the server)
      operationId: getWebAsset
      security:
        - {}
      responses:
        '200':
          description: The file.
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
            text/html:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
  /jobs/{jobId}/inputs:
    parameters:
      - $ref: '#/components/parameters/jobId'
    get:
      tags: [jobs]
      summary: A job's inputs as submitted
      description: |
        The inputs object of the execute request, at every state of the job (queued, running,
        failed, dismissed or successful). The resolved parameters after defaults are in the
        result's `provenance.params`.
      operationId: getInputs
      responses:
        '200':
          description: The job's inputs.
          content:
            application/json:
              schema:
                type: object
                required: [jobID, processID, inputs]
                properties:
                  jobID: {type: string}
                  processID: {type: string}
                  inputs: {type: object, additionalProperties: true}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '405': {$ref: '#/components/responses/MethodNotAllowed'}
components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: Only when the server was started with --token / DEMCAL_TOKEN.
  parameters:
    processID:
      name: processID
      in: path
      required: true
      schema:
        type: string
        enum: [custom, genesis, ucs, biaxial, brazilian, calibrate_static, wave, sweep, calibrate, wave_knobs]
    jobId:
      name: jobId
      in: path
      required: true
      description: A UUID.
      schema: {type: string}
    status:
      name: status
      in: query
      required: false
      description: One status or a comma-separated list.
      schema: {type: string, example: 'running,accepted'}
    processIDQuery:
      name: processID
      in: query
      required: false
      schema: {type: string}
    parent:
      name: parent
      in: query
      required: false
      description: Only the children of this job (a sweep's or calibration's runs).
      schema: {type: string}
    limit:
      name: limit
      in: query
      required: false
      schema: {type: integer, minimum: 1, maximum: 1000, default: 50}
    cursor:
      name: cursor
      in: query
      required: false
      description: Opaque paging cursor, taken from a `next` link.
      schema: {type: integer, minimum: 1}
    partial:
      name: partial
      in: query
      required: false
      schema: {type: boolean, default: false}
  responses:
    BadRequest:
      description: Malformed JSON, too deep nesting, a malformed request or query parameter.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unauthorized:
      description: A bearer token is required and was missing or wrong.
      headers:
        WWW-Authenticate:
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotFound:
      description: No such path, process (no-such-process), job (no-such-job), or the result is not ready (result-not-ready).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    MethodNotAllowed:
      description: The method is not allowed on this path; the Allow header lists those that are.
      headers:
        Allow:
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Conflict:
      description: The job cannot be removed in its current state.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Gone:
      description: The job was dismissed before it produced results.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    PayloadTooLarge:
      description: The request body exceeds the server's limit (--max-body).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    UnsupportedMediaType:
      description: The body must be application/json.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Unprocessable:
      description: Inputs that fail the scene's validation, or a job over the job-size cap (--max-cost).
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    HeaderTooLarge:
      description: The request header exceeds 8 KiB.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    ServiceUnavailable:
      description: The job store is busy or the server is shutting down; retry.
      headers:
        Retry-After:
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    ServerError:
      description: The job failed (its message is the detail), or an internal error.
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
  schemas:
    Link:
      type: object
      required: [href]
      properties:
        href: {type: string}
        rel: {type: string}
        type: {type: string}
        title: {type: string}
    LandingPage:
      type: object
      required: [links]
      properties:
        title: {type: string}
        description: {type: string}
        links:
          type: array
          items: {$ref: '#/components/schemas/Link'}
    ConfClasses:
      type: object
      required: [conformsTo]
      properties:
        conformsTo:
          type: array
          items: {type: string}
    Health:
      type: object
      required: [status]
      properties:
        status: {type: string, enum: [ok]}
    JobControlOption:
      type: string
      enum: [sync-execute, async-execute, dismiss]
    ProcessSummary:
      type: object
      required: [id, version, jobControlOptions, links]
      properties:
        id: {type: string}
        title: {type: string}
        description: {type: string}
        version: {type: string}
        jobControlOptions:
          type: array
          items: {$ref: '#/components/schemas/JobControlOption'}
        outputTransmission:
          type: array
          items: {type: string, enum: [value, reference]}
        dem:composite:
          type: boolean
          description: A sweep or calibration, run as a parent job with child jobs.
        links:
          type: array
          items: {$ref: '#/components/schemas/Link'}
    ProcessList:
      type: object
      required: [processes, links]
      properties:
        processes:
          type: array
          items: {$ref: '#/components/schemas/ProcessSummary'}
        links:
          type: array
          items: {$ref: '#/components/schemas/Link'}
    InputDescription:
      type: object
      required: [schema, description, minOccurs, maxOccurs]
      properties:
        title: {type: string}
        description: {type: string}
        schema:
          type: object
          description: A JSON Schema fragment (type, range or enum, default of the parameter).
          additionalProperties: true
        minOccurs: {type: integer, description: '1 = required'}
        maxOccurs: {type: integer}
        dem:unit: {type: string, description: 'SI unit ("Pa", "m", "s", ...; "-" = dimensionless)'}
    OutputDescription:
      type: object
      required: [schema]
      properties:
        title: {type: string}
        description: {type: string}
        schema:
          type: object
          additionalProperties: true
    Limits:
      type: object
      required: [maxBodyBytes, maxCost, maxJsonDepth]
      properties:
        maxBodyBytes: {type: integer}
        maxCost: {type: number, description: 'job-size cap in particle-steps'}
        costUnit: {type: string}
        maxJsonDepth: {type: integer}
    Process:
      allOf:
        - $ref: '#/components/schemas/ProcessSummary'
        - type: object
          required: [inputs, outputs]
          properties:
            inputs:
              type: object
              additionalProperties: {$ref: '#/components/schemas/InputDescription'}
            outputs:
              type: object
              additionalProperties: {$ref: '#/components/schemas/OutputDescription'}
            dem:limits: {$ref: '#/components/schemas/Limits'}
            dem:executeRequest: {type: string}
    ExecuteRequest:
      type: object
      additionalProperties: false
      properties:
        inputs:
          type: object
          description: >-
            The scene's parameters (see GET /processes/{processID}). Every scene but custom also
            takes model_from: the id of a successful calibrate_static job (or its "parameters"
            object), whose static micro-parameters the scene then uses where the inputs do not
            name them, and allow_unusual (boolean, default false): without it a modulus below
            1e6 Pa, a strength below 1e4 Pa, emod and pb_emod more than 1e3 x apart or a confining
            stress above 1e-3 x emod is a 422 naming the field and the likely unit; with it the job
            runs and its result lists the findings in unusual_inputs and first in warnings.
          additionalProperties: true
        outputs:
          type: object
          description: Accepted and ignored; every output is returned by value.
          additionalProperties: true
        response:
          type: string
          enum: [document]
    StatusCode:
      type: string
      enum: [accepted, running, successful, failed, dismissed]
    StatusInfo:
      type: object
      required: [jobID, status, type, links, created, updated, progress]
      properties:
        jobID: {type: string}
        processID: {type: string}
        type: {type: string, enum: [process]}
        status: {$ref: '#/components/schemas/StatusCode'}
        message: {type: string}
        created: {type: string, format: date-time}
        started: {type: string, format: date-time}
        finished: {type: string, format: date-time}
        updated: {type: string, format: date-time}
        progress: {type: integer, minimum: 0, maximum: 100}
        dem:attempt:
          type: integer
          description: How many times a worker has started this job (kept across restarts).
        dem:parent:
          type: string
          description: The parent job of a sweep's or calibration's child.
        dem:childIndex:
          type: integer
          description: The order in which the parent's plan asked for this child.
        dem:children:
          type: object
          description: A composite job's children so far.
          required: [total, done]
          properties:
            total: {type: integer}
            done: {type: integer}
        links:
          type: array
          items: {$ref: '#/components/schemas/Link'}
    JobList:
      type: object
      required: [jobs, links]
      properties:
        jobs:
          type: array
          items: {$ref: '#/components/schemas/StatusInfo'}
        numberReturned: {type: integer}
        links:
          type: array
          items: {$ref: '#/components/schemas/Link'}
    Result:
      type: object
      description: >-
        The scene's result document, as printed by demcal-run (with a provenance object). Shared
        keys: warnings (the scene's; with allow_unusual the UNUSUAL INPUT findings first),
        unusual_inputs, specimen_warnings (genesis's about the packing used, once), and for a
        sweep or calibration run on the server child_jobs (the children's ids in plan order: row
        k of a sweep, entry k of a calibration's history). A calibration that did not converge has
        beta_n and eta_achieved null and best_beta_n, best_eta for the closest run.
      additionalProperties: true
      properties:
        warnings: {type: array, items: {type: string}}
        specimen_warnings: {type: array, items: {type: string}}
        unusual_inputs:
          type: array
          items: {$ref: '#/components/schemas/FieldError'}
        child_jobs: {type: array, items: {type: string}}
        provenance:
          type: object
          additionalProperties: true
          properties:
            job_id: {type: string}
            host: {type: string}
            started: {type: string, format: date-time}
            finished: {type: string, format: date-time}
            specimen_cache_key: {type: string}
    FieldError:
      type: object
      required: [pointer, message]
      properties:
        pointer:
          type: string
          description: JSON pointer into the request body ("" = the whole body).
        message: {type: string}
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status, detail]
      properties:
        type:
          type: string
          description: An OGC exception URI (no-such-job, no-such-process, result-not-ready) or urn:demcal:problem:<slug>.
        title: {type: string}
        status: {type: integer}
        detail: {type: string}
        instance: {type: string}
        errors:
          type: array
          items: {$ref: '#/components/schemas/FieldError'}
