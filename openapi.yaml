openapi: 3.1.0
info:
  title: spinedose
  description: 'Lower-back risk of seat shock and vibration: ISO 2631-5 (S_ed, R), ISO 2631-1 / EU 2002/44/EC (a_w, VDV, A(8)), a 4-body spine model and the Ayari injury risk factor. Errors are RFC 9457 problem+json. Every /api/v1 route is rate limited per tenant and node (a token bucket of the tenant''s requests per minute): beyond, 429 `rate_limited` with Retry-After; answers carry `RateLimit-Policy` and `RateLimit` (draft-ietf-httpapi-ratelimit-headers).'
  license:
    name: MIT OR Apache-2.0
  version: 0.1.0
paths:
  /api/v1/assessments:
    get:
      tags:
      - assessments
      summary: List assessments, newest first.
      description: |-
        Items are summaries (ids, kind, status, the recording's labels, headline figures); `?include=report` adds
        each report. With `Accept: text/csv`, one row per *measured* assessment (unless `kind` says otherwise)
        with its headline figures (the columns below), and the next page's address in a `Link: <…>;
        rel="next"` header.
      operationId: list_assessments
      parameters:
      - name: status
        in: query
        required: false
        schema:
          $ref: '#/components/schemas/Status'
      - name: kind
        in: query
        description: '`measured` or `scenario` (default: both; the CSV: `measured`).'
        required: false
        schema:
          $ref: '#/components/schemas/AssessmentKind'
      - name: include
        in: query
        description: '`report`: each item carries its report (the list''s items are summaries otherwise).'
        required: false
        schema:
          type: string
          description: What a list item carries beyond its summary.
          enum:
          - report
      - name: recording_id
        in: query
        required: false
        schema:
          $ref: '#/components/schemas/RecordingId'
      - name: operator_id
        in: query
        description: The recording's operator.
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: vehicle_id
        in: query
        description: The recording's vehicle.
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: cursor
        in: query
        description: The previous page's `next_cursor`.
        required: false
        schema:
          $ref: '#/components/schemas/AssessmentId'
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      responses:
        '200':
          description: 'One page of assessments. As text/csv (`Accept: text/csv`): a header line, then one row per assessment, newest first; figures as in the report JSON (full precision, SI units in the names), empty when not done or when the section is null. Columns: `id`, `recording_id`; `status` (queued|running|done|failed); `created_at`, `finished_at` (RFC 3339); `a8_ms2` daily A(8) = the highest axis (Directive 2002/44/EC Annex A.1, k included) and `a8_axis`; `a8_x_ms2`, `a8_y_ms2`, `a8_z_ms2` each axis'' A_j(8); `vdv_ms175` daily VDV (highest axis, k included, m/s^1.75) and `vdv_axis`; `eu_a8`, `eu_vdv` the classes below_action|above_action|above_limit of the profile used; `s_ed_mpa` ISO 2631-5:2004 daily compressive dose S_ed and `s_ed_risk` (low|moderate|high); `r` the 2004 risk factor R at the end of the exposure years and `r_risk`; `s_d_2018_mpa`, `r_2018`, `p_injury_2018` ISO 2631-5:2018 Annex C S_d, R and the injury probability P (0..1); `l5s1_force_max_n` the spine model''s maximum L5/S1 compression force (static + dynamic, N); `irf_max_percent` the maximum injury risk factor of the model route (%); `kind` measured|scenario and `baseline_assessment_id` (a scenario''s); the recording''s `operator_id`, `vehicle_id` and `measured_at`; the request''s `activity`.'
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_AssessmentSummary'
            text/csv:
              schema:
                type: string
        '400':
          description: A query parameter does not parse or is out of range
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A label filter is too long or holds control characters
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - assessments
      summary: Queue an assessment of a recording.
      description: |-
        With `Idempotency-Key`, a retry with the same recording and request (defaults filled in) returns the
        first assessment and queues nothing (`Idempotent-Replayed: true`); the same key with another request
        is a 422 `idempotency_key_reused`.
      operationId: create_assessment
      parameters:
      - name: Idempotency-Key
        in: header
        description: Makes a retried submission return the first assessment (1–255 visible ASCII characters; anything else is a 400)
        required: false
        schema:
          type:
          - string
          - 'null'
          maxLength: 255
          minLength: 1
          pattern: ^[!-~]+$
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/NewAssessment'
        required: true
      responses:
        '202':
          description: Queued (or, for a replayed Idempotency-Key, the first assessment)
          headers:
            Idempotent-Replayed:
              schema:
                type: string
              description: '`true` when an Idempotency-Key returned an earlier assessment'
            Location:
              schema:
                type: string
              description: Path to poll
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AssessmentView'
        '400':
          description: The body is not JSON, or the Idempotency-Key is malformed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: 'The recording is open (appendable, `recording_open`): close it first'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: The body is larger than 64 KiB
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A field is unknown, of the wrong type or out of range (`field` names it), or the Idempotency-Key was used with another request
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant has as many assessments queued or running as it may (`too_many_queued_jobs`, see Retry-After); or the tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            Retry-After:
              schema:
                type: integer
                format: int64
                minimum: 0
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Queue full (see Retry-After)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}:
    get:
      tags:
      - assessments
      summary: Status, progress and (when done) the report of an assessment.
      operationId: get_assessment
      parameters:
      - name: id
        in: path
        description: Assessment id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: The assessment
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AssessmentView'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    delete:
      tags:
      - assessments
      summary: Delete an assessment, with its scenarios (results, series).
      description: |-
        When it was its recording's current measured assessment, the previous done measured one is current
        again (or the recording has none): the operator's days, working life, fleet figures and PDFs follow at
        once. Refused with 409 `assessment_busy` while it or a scenario of it is queued or running, unless
        `erase=true`. Audited.
      operationId: delete_assessment
      parameters:
      - name: id
        in: path
        description: Assessment id
        required: true
        schema:
          type: string
      - name: erase
        in: query
        description: 'Erase: delete even while it (or a scenario of it) is queued or running; audited as an erasure.'
        required: false
        schema:
          type: boolean
      responses:
        '204':
          description: Deleted (erased with `erase=true`)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
        '400':
          description: '`erase` is not `true` or `false`, or an unknown query parameter'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: It or a scenario of it is queued or running (`assessment_busy`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/plots/{name}:
    get:
      tags:
      - assessments
      summary: |-
        An SVG plot of a done assessment: `seat_acceleration`, `l5s1_force`, `seat_force`, `r_by_year`
        (ISO 2631-5:2004, with the R bands 0.8 and 1.2), `r_by_year_2018` (with the R of 10 / 50 / 90 % injury
        probability for the subject's sex), `irf_curve` (with the 30 % line).
      operationId: assessment_plot
      parameters:
      - name: id
        in: path
        required: true
        schema:
          type: string
      - name: name
        in: path
        description: Plot name with `.svg`, e.g. `r_by_year.svg`
        required: true
        schema:
          type: string
      responses:
        '200':
          description: SVG image
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            image/svg+xml:
              schema:
                type: string
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment or plot, or its report section is null
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Not done yet
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/report.pdf:
    get:
      tags:
      - assessments
      summary: |-
        A done assessment as a PDF: the recording, exposure and subject, the headline figures with their
        classes, the per-axis tables, the plots (vectors), the conventions and methods with their clauses, the
        software version, the input's content hash where one is stored, and page numbers.
      operationId: assessment_report_pdf
      parameters:
      - name: id
        in: path
        description: Assessment id
        required: true
        schema:
          type: string
      - name: paper
        in: query
        description: '`a4` (the default) or `letter`.'
        required: false
        schema:
          type: string
          description: The paper a report is laid out on.
          enum:
          - a4
          - letter
      responses:
        '200':
          description: The report (a PDF document)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/pdf:
              schema:
                $ref: '#/components/schemas/FileBytes'
        '400':
          description: '`paper` is neither a4 nor letter'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Not done (queued, running or failed)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/series/{signal}:
    get:
      tags:
      - assessments
      summary: |-
        A model time series of a done assessment (`seat_z`, `pelvis_z`, `lower_torso_z`, `upper_torso_z`,
        `head_neck_z`, `seat_force`, `l5s1_force`).
      operationId: assessment_series
      parameters:
      - name: id
        in: path
        required: true
        schema:
          type: string
      - name: signal
        in: path
        description: Signal name
        required: true
        schema:
          type: string
      - name: max_points
        in: query
        description: Most points returned (min/max decimation), 2..=10000, default 2000.
        required: false
        schema:
          type: integer
          format: int32
          maximum: 10000
          minimum: 2
      responses:
        '200':
          description: The decimated signal
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/SeriesView'
        '400':
          description: A query parameter does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment or signal
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Not done yet
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/assessments/{id}/what-if:
    post:
      tags:
      - assessments
      summary: Queue a what-if assessment of a done assessment.
      description: |-
        The body is one scenario: `{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio":
        0.3}}}` (with optional `fore_aft` and `lateral` suspensions; needs the recording's `floor_z`, and
        `floor_x` / `floor_y` for those), `{"daily_exposure_h": 4}` or `{"body_mass_kg": 95}`. The new
        assessment has `baseline_assessment_id`; its report adds `comparison`. `Idempotency-Key` works as for
        `POST /api/v1/assessments`.
      operationId: create_what_if
      parameters:
      - name: id
        in: path
        description: The baseline assessment's id
        required: true
        schema:
          type: string
      - name: Idempotency-Key
        in: header
        description: Makes a retried submission return the first assessment (1–255 visible ASCII characters; anything else is a 400)
        required: false
        schema:
          type:
          - string
          - 'null'
          maxLength: 255
          minLength: 1
          pattern: ^[!-~]+$
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Scenario'
        required: true
      responses:
        '202':
          description: Queued (or, for a replayed Idempotency-Key, the first assessment)
          headers:
            Location:
              schema:
                type: string
              description: Path to poll
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/AssessmentView'
        '400':
          description: The body is not JSON, or the Idempotency-Key is malformed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such assessment for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: The baseline is not done yet (`assessment_not_done`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: The body is larger than 64 KiB
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A field is unknown or out of range (`field` names it); the recording lacks the floor channel a seat scenario needs (`scenario_needs_floor`); the baseline is itself a what-if (`invalid_scenario`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant has as many assessments queued or running as it may; or the tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            Retry-After:
              schema:
                type: integer
                format: int64
                minimum: 0
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Queue full (see Retry-After)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/audit:
    get:
      tags:
      - audit
      summary: 'The tenant''s audit trail, newest first: keys created and revoked, deletions, erasures, exports.'
      operationId: list_audit
      parameters:
      - name: cursor
        in: query
        description: The previous page's `next_cursor`.
        required: false
        schema:
          $ref: '#/components/schemas/AuditId'
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      responses:
        '200':
          description: One page of audit events
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_AuditEvent'
        '400':
          description: A query parameter does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators:
    get:
      tags:
      - operators
      summary: List operators with their last-30-day figures and R at retirement, newest first or by risk.
      operationId: list_operators
      parameters:
      - name: cursor
        in: query
        description: The previous page's `next_cursor` (opaque; only valid with the same `sort`; empty is the first page).
        required: false
        schema:
          type: string
          maxLength: 64
          pattern: ^[0-9a-f-]*$
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      - name: sort
        in: query
        description: '`newest` (default) or `risk`.'
        required: false
        schema:
          type: string
          description: The order of the operator list.
          enum:
          - newest
          - risk
      - name: vehicle_id
        in: query
        description: Only operators with a recording carrying this machine label.
        required: false
        schema:
          type: string
      responses:
        '200':
          description: One page of operators
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_OperatorView'
        '400':
          description: A query parameter does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - operators
      summary: Create an operator.
      operationId: create_operator
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/NewOperator'
        required: true
      responses:
        '201':
          description: Created
          headers:
            Location:
              schema:
                type: string
              description: Path of the operator
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/OperatorView'
        '400':
          description: The body is not JSON
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: The tenant has an operator with this external_id
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: The body is larger than 64 KiB
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A field is out of range (`field` names it)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators/{id}:
    get:
      tags:
      - operators
      summary: Get an operator.
      operationId: get_operator
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: The operator
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/OperatorView'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    delete:
      tags:
      - operators
      summary: Delete an operator. Refused with 409 while recordings carry its `external_id`, unless `cascade=true`.
      operationId: delete_operator
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      - name: cascade
        in: query
        description: Also delete the recordings labelled with the operator's `external_id` and their assessments.
        required: false
        schema:
          type: boolean
      - name: erase
        in: query
        description: |-
          Erase: the operator, every recording labelled with it and all stored of them (samples, results,
          series), so nothing of it remains in the database or the blob store (implies `cascade`).
        required: false
        schema:
          type: boolean
      responses:
        '204':
          description: Deleted
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
        '400':
          description: '`cascade` is not true or false'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Recordings carry the operator's external_id
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    patch:
      tags:
      - operators
      summary: Change an operator's profile (JSON merge patch; `external_id` does not change).
      operationId: patch_operator
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/OperatorPatch'
        required: true
      responses:
        '200':
          description: The patched operator
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/OperatorView'
        '400':
          description: The body is not JSON
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: The body is larger than 64 KiB
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A field is out of range (`field` names it)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators/{id}/days:
    get:
      tags:
      - operators
      summary: 'An operator''s days: each day combines the latest done assessment of each of that day''s recordings.'
      description: 'With `Accept: text/csv`, the same rows as CSV (one per day).'
      operationId: operator_days
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      - name: from
        in: query
        description: First day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      - name: to
        in: query
        description: Last day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      responses:
        '200':
          description: The days, oldest first
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                type: array
                items:
                  $ref: '#/components/schemas/DayView'
            text/csv:
              schema:
                type: string
        '400':
          description: A date does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A day's activities add up to more than 24 h (`detail` names the date)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators/{id}/plots/{name}:
    get:
      tags:
      - operators
      summary: |-
        An SVG plot of an operator: `days` (daily A(8) and VDV against the action and limit values, within
        `from`/`to`) or `working-life` (R year by year, recorded / assumed / projected).
      operationId: operator_plot
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      - name: name
        in: path
        description: '`days.svg` or `working-life.svg`'
        required: true
        schema:
          type: string
      - name: from
        in: query
        description: First day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      - name: to
        in: query
        description: Last day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      responses:
        '200':
          description: SVG image
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            image/svg+xml:
              schema:
                type: string
        '400':
          description: A date does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator or plot
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The days cannot be combined, or the working life needs `birth_year` or a day with S_ed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators/{id}/report.pdf:
    get:
      tags:
      - operators
      summary: |-
        An operator as a PDF: the profile, the period's days with their activities, the daily A(8) and VDV
        against the Directive's action and limit values (table and plot), and the working-life R year by year
        (table and plot), or why there is none (no `birth_year`, no day with S_ed).
      operationId: operator_report_pdf
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      - name: from
        in: query
        description: First day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      - name: to
        in: query
        description: Last day, YYYY-MM-DD (inclusive; open when absent).
        required: false
        schema:
          type: string
          format: date
      - name: paper
        in: query
        description: '`a4` (the default) or `letter`.'
        required: false
        schema:
          type: string
          description: The paper a report is laid out on.
          enum:
          - a4
          - letter
      responses:
        '200':
          description: The report (a PDF document)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/pdf:
              schema:
                type: string
        '400':
          description: A date does not parse, or `paper` is neither a4 nor letter
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A day's activities add up to more than 24 h (`detail` names the date)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/operators/{id}/working-life:
    get:
      tags:
      - operators
      summary: |-
        An operator's working life: ISO 2631-5:2004 R year by year from the recorded days' S_ed, as of today
        (UTC).
      operationId: operator_working_life
      parameters:
      - name: id
        in: path
        description: Operator id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: R to date and at retirement, year by year
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/WorkingLife'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such operator for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The operator lacks `birth_year`, or no day has an S_ed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings:
    get:
      tags:
      - recordings
      summary: List recordings, newest first.
      operationId: list_recordings
      parameters:
      - name: operator_id
        in: query
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: vehicle_id
        in: query
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: cursor
        in: query
        description: The previous page's `next_cursor`.
        required: false
        schema:
          $ref: '#/components/schemas/RecordingId'
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      responses:
        '200':
          description: One page of recordings
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_RecordingSummary'
        '400':
          description: A query parameter does not parse or is out of range
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: A label filter is too long or holds control characters
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - recordings
      summary: Upload a recording.
      description: |-
        The body is the file (`text/csv`, `application/json`, `application/octet-stream` = raw f32 LE x,y,z,
        `audio/wav` = WAV, also `audio/x-wav`, `audio/wave`) or
        `multipart/form-data` with a `file` part and an optional `metadata` JSON part (labels). Decoding options
        and labels are query parameters. With `Idempotency-Key`, a repeat of the same request returns the first
        result; the same key with a different request is 422.

        With `open=true` the recording is appendable instead: the body is its segment 0 (201 with `status:
        open`), `PUT /api/v1/recordings/{id}/segments/{seq}` appends, `POST /api/v1/recordings/{id}/close`
        completes it.

        `Content-Encoding: gzip` or `zstd` (the whole body, multipart included) is decompressed as it arrives;
        the upload limit applies to the decompressed bytes, so a body that inflates past it is a 413 however
        small it was sent. A corrupt or truncated compressed body is a 400 `invalid_encoding`, another coding a
        415 `unsupported_encoding`; neither stores anything. The idempotency key compares the decompressed body.
      operationId: upload_recording
      parameters:
      - name: format
        in: query
        description: '`csv`, `json`, `raw-f32le` or `wav`; inferred from the content type or file name when absent.'
        required: false
        schema:
          $ref: '#/components/schemas/Format'
      - name: units
        in: query
        description: |-
          `m/s2`, `g` or `mg`; inferred from the header or defaulting to m/s². Units that contradict the
          file's own (a `_g` header, a `# units=` comment, JSON `units`) are refused (`units_conflict`).
        required: false
        schema:
          $ref: '#/components/schemas/Units'
      - name: units_override
        in: query
        description: |-
          Read the samples in `units` even where the file names others; the report warns
          `units_overridden`.
        required: false
        schema:
          type: boolean
      - name: sample_rate_hz
        in: query
        description: Required for raw-f32le and for CSV without a time column; above 0, at most 100 000 Hz.
        required: false
        schema:
          type: number
          format: double
          maximum: 100000
          exclusiveMinimum: 0
      - name: axis_map
        in: query
        description: Axis mapping to ISO basicentric axes, e.g. `x=-y,y=x,z=z`.
        required: false
        schema:
          type: string
      - name: scale_ms2_per_unit
        in: query
        description: |-
          WAV calibration in m/s² per sample unit: one value, or one per channel comma-separated
          (`0.001,0.001,0.002`). Required for integer PCM WAV; float WAV is in `units` without it.
        required: false
        schema:
          type: string
      - name: channels
        in: query
        description: |-
          What each WAV channel holds, in the file's order, comma-separated: `x`, `y`, `z` (or `seat_x`,
          `seat_y`, `seat_z`) each once, `floor_x` … `head_z`, or `-` for an unused channel (`z,x,y`,
          `-,x,y,z`). Without it channels 1–3 are x, y, z.
        required: false
        schema:
          type: string
      - name: resample_irregular
        in: query
        description: Resample a recording with irregular timestamps instead of refusing it.
        required: false
        schema:
          type: boolean
      - name: open
        in: query
        description: |-
          Open an appendable recording instead: the body (possibly empty) is its segment 0, more follow
          with `PUT /api/v1/recordings/{id}/segments/{seq}`, and `POST …/close` completes it. Its format must
          be known now (`format`, `file_name` or the content type); multipart is not taken.
        required: false
        schema:
          type: boolean
      - name: file_name
        in: query
        description: The file's name (its extension may tell the format); a label.
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: operator_id
        in: query
        description: 'The operator''s `external_id`: 1 to 200 characters, no control characters.'
        required: false
        schema:
          type: string
          maxLength: 200
          minLength: 1
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: vehicle_id
        in: query
        description: 'A label: at most 200 characters, no control characters.'
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: measured_at
        in: query
        description: When it was measured (RFC 3339 names the operator's day); a label.
        required: false
        schema:
          type: string
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      - name: Idempotency-Key
        in: header
        description: Makes a retried upload return the first result (1–255 visible ASCII characters; anything else is a 400)
        required: false
        schema:
          type:
          - string
          - 'null'
          maxLength: 255
          minLength: 1
          pattern: ^[!-~]+$
      - name: Content-Encoding
        in: header
        description: '`gzip` or `zstd` for a compressed body (decompressed as it arrives; the upload limit counts the decompressed bytes), or `identity`; any other coding is 415'
        required: false
        schema:
          $ref: '#/components/schemas/UploadCoding'
      requestBody:
        description: The recording file, or multipart with `file` and `metadata`
        content:
          application/json:
            schema:
              type: object
          application/octet-stream:
            schema:
              $ref: '#/components/schemas/FileBytes'
          audio/wav:
            schema:
              $ref: '#/components/schemas/FileBytes'
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/UploadForm'
          text/csv:
            schema:
              $ref: '#/components/schemas/FileBytes'
        required: true
      responses:
        '200':
          description: A repeat of an idempotent upload
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '201':
          description: Stored
          headers:
            Location:
              schema:
                type: string
              description: Path of the recording
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '400':
          description: Bad query parameter or multipart body, or a compressed body that is corrupt or cut short (`invalid_encoding`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '408':
          description: The body stalled past the body idle timeout, or the upload took longer than the upload timeout
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Larger than the upload limit (`payload_too_large`; for a compressed body, once decompressed), or a `metadata` part over 64 KiB; or the upload alone is larger than the tenant's stored-bytes quota (`tenant_quota_exceeded`, with `quota_bytes` and `upload_bytes`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Unsupported content type (`unsupported_media_type`) or `Content-Encoding` (`unsupported_encoding`, with `Accept-Encoding` listing the accepted ones)
          headers:
            Accept-Encoding:
              schema:
                type: string
              description: 'With `unsupported_encoding`: the codings accepted (`gzip, zstd, identity`)'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The file is not a valid recording (with code, line, column, field), or a label is too long or holds control characters
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant has as many uploads in progress as it may (see Retry-After); or the tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            Retry-After:
              schema:
                type: integer
                format: int32
                minimum: 0
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: The node has as many uploads in progress as it takes (see Retry-After)
          headers:
            Retry-After:
              schema:
                type: integer
                format: int32
                minimum: 0
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '507':
          description: No room to store it (disk, file-size limit or quota full); nothing stored before changed; or the upload would take the tenant past its stored-bytes quota (`tenant_storage_full`, with `quota_bytes`, `used_bytes` and `upload_bytes`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings/{id}:
    get:
      tags:
      - recordings
      summary: Get a recording's summary.
      operationId: get_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: The recording
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    delete:
      tags:
      - recordings
      summary: |-
        Delete a recording. Refused with 409 while assessments refer to it, unless `cascade=true` (the
        operator's days no longer count it) or `erase=true` (nothing of it remains).
      operationId: delete_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      - name: cascade
        in: query
        description: Also delete its assessments (results, series); refused while one is queued or running.
        required: false
        schema:
          type: boolean
      - name: erase
        in: query
        description: |-
          Erase: delete the recording with its samples and every assessment of it (results, series, even
          queued or running ones), so nothing of it remains in the database or the blob store.
        required: false
        schema:
          type: boolean
      responses:
        '204':
          description: Deleted (erased with `erase=true`)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
        '400':
          description: '`cascade` or `erase` is not `true` or `false`'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Assessments refer to the recording (`recording_in_use`), or with `cascade` one is queued or running (`recording_busy`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    patch:
      tags:
      - recordings
      summary: 'Date a recording (`measured_at`), e.g. one uploaded without a time: it joins its operator''s day at once.'
      description: |-
        `measured_at_source` becomes `request`. The day's `operator.day_*` webhooks are checked as after an
        assessment. Assessments already done keep their figures; the age an operator's profile gives follows
        the new year only in a new assessment.
      operationId: patch_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/RecordingPatch'
        required: true
      responses:
        '200':
          description: The recording, dated
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '400':
          description: The body is not JSON
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: '`measured_at` is not an RFC 3339 time, or a field is unknown (`field` names it)'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings/{id}/close:
    post:
      tags:
      - recordings
      summary: Close an open recording.
      description: |-
        Its segments are joined into the one document they were cut from and decoded as a whole, so the
        recording holds exactly the samples of the same bytes uploaded in one piece; it is then `complete`
        and can be assessed. Closing a complete recording again returns it (200). A joined document that does
        not decode is 422 naming the segment and its line, and the recording stays open.
      operationId: close_recording
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: Complete
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: 'The recording failed an idle close (`recording_not_open`), or a segment arrived while it closed (`close_raced`: close again)'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The joined segments do not decode (code, `segment`, `line`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '507':
          description: No room to store the samples; nothing stored before changed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/recordings/{id}/segments/{seq}:
    put:
      tags:
      - recordings
      summary: Append a segment to an open recording.
      description: |-
        The body is segment `seq` as a whole document in the recording's format (fixed when it was opened;
        the content type is not consulted): a CSV segment may repeat the header, a JSON or WAV segment is a
        whole file at the recording's rate. Segments are numbered 0, 1, 2, … (the open request's body is 0)
        and stored in order; each is stored durably before the answer. The same bytes again are a repeat
        (200); other bytes under a stored number, a number that is not the next, or a closed recording are
        409; a segment whose time does not continue the previous one (by the rule a whole file's steps are
        held to) is 422 with its own `line` and `segment`. `Content-Encoding: gzip` or `zstd` is accepted.
      operationId: append_segment
      parameters:
      - name: id
        in: path
        description: Recording id
        required: true
        schema:
          type: string
      - name: seq
        in: path
        description: 'Segment number: 0, 1, 2, … in order'
        required: true
        schema:
          type: integer
          format: int32
          minimum: 0
      - name: Content-Encoding
        in: header
        description: '`gzip` or `zstd` for a compressed segment, or `identity`'
        required: false
        schema:
          $ref: '#/components/schemas/UploadCoding'
      requestBody:
        description: 'The segment: a whole document in the recording''s format'
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/FileBytes'
          application/octet-stream:
            schema:
              $ref: '#/components/schemas/FileBytes'
          audio/wav:
            schema:
              $ref: '#/components/schemas/FileBytes'
          text/csv:
            schema:
              $ref: '#/components/schemas/FileBytes'
        required: true
      responses:
        '200':
          description: The same bytes were stored under this number before (a retry)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '201':
          description: Stored; the recording as it now stands
          headers:
            Location:
              schema:
                type: string
              description: Path of the recording
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/RecordingSummary'
        '400':
          description: '`seq` is not a number, or a compressed body is corrupt (`invalid_encoding`)'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such recording for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '409':
          description: Other bytes under a stored number (`segment_conflict`), not the next number (`segment_out_of_order`, with `expected_seq`), or the recording is closed (`recording_not_open`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Larger than the segment limit, or the segments together larger than the upload limit
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: A multipart body or an unsupported `Content-Encoding`
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The segment does not decode or does not continue the previous one (code, `segment`, `line`, `column`, `field`)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '507':
          description: No room to store it (`insufficient_storage`), or the tenant is at its stored-bytes quota (`tenant_storage_full`); nothing stored before changed
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/webhooks:
    get:
      tags:
      - webhooks
      summary: List the tenant's webhooks, newest first.
      operationId: list_webhooks
      parameters:
      - name: cursor
        in: query
        description: The previous page's `next_cursor` (empty is the first page).
        required: false
        schema:
          type: string
          maxLength: 64
          pattern: ^[0-9a-f-]*$
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      responses:
        '200':
          description: One page of webhooks (without their secrets)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_WebhookView'
        '400':
          description: A query parameter does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    post:
      tags:
      - webhooks
      summary: Subscribe a URL to events. The answer holds the signing secret, shown only here.
      operationId: create_webhook
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/NewWebhook'
        required: true
      responses:
        '201':
          description: Created; `secret` is shown only in this answer
          headers:
            Location:
              schema:
                type: string
              description: Path of the webhook
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/CreatedWebhookView'
        '400':
          description: The body is not JSON
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: The body is larger than 64 KiB
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '415':
          description: Not application/json
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: The URL is not an absolute http(s) URL, its target is forbidden (`webhook_target_forbidden`) or does not resolve, or an event type is unknown (`field` names it)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/webhooks/{id}:
    get:
      tags:
      - webhooks
      summary: Get a webhook (without its secret).
      operationId: get_webhook
      parameters:
      - name: id
        in: path
        description: Webhook id
        required: true
        schema:
          type: string
      responses:
        '200':
          description: The webhook
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/WebhookView'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such webhook for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
    delete:
      tags:
      - webhooks
      summary: Delete a webhook with its delivery log; its pending deliveries are never attempted.
      operationId: delete_webhook
      parameters:
      - name: id
        in: path
        description: Webhook id
        required: true
        schema:
          type: string
      responses:
        '204':
          description: Deleted
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such webhook for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /api/v1/webhooks/{id}/deliveries:
    get:
      tags:
      - webhooks
      summary: 'A webhook''s deliveries, newest first: each event''s status, attempts and last outcome.'
      operationId: list_webhook_deliveries
      parameters:
      - name: id
        in: path
        description: Webhook id
        required: true
        schema:
          type: string
      - name: cursor
        in: query
        description: The previous page's `next_cursor` (empty is the first page).
        required: false
        schema:
          type: string
          maxLength: 64
          pattern: ^[0-9a-f-]*$
      - name: limit
        in: query
        description: Page size, 1..=500 (default 50).
        required: false
        schema:
          type: integer
          format: int32
          maximum: 500
          minimum: 1
      responses:
        '200':
          description: One page of deliveries
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Page_DeliveryView'
        '400':
          description: A query parameter does not parse
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '401':
          description: Missing or invalid API key
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: No such webhook for this tenant
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: The tenant's request rate is at its limit (`rate_limited`, see Retry-After and RateLimit)
          headers:
            RateLimit:
              schema:
                type: string
              description: 'The tenant''s current service limit on this node (draft-ietf-httpapi-ratelimit-headers): `"default";r=<requests available now>;t=<seconds until one more>`'
            RateLimit-Policy:
              schema:
                type: string
              description: 'The tenant''s request-rate policy (draft-ietf-httpapi-ratelimit-headers): `"default";q=<requests per minute>;w=60`'
            Retry-After:
              schema:
                type: integer
              description: Seconds to wait
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - bearer: []
  /healthz:
    get:
      tags:
      - operations
      summary: Alive.
      operationId: healthz
      responses:
        '200':
          description: The process is alive
          content:
            text/plain:
              schema:
                type: string
  /metrics:
    get:
      tags:
      - operations
      summary: |-
        Prometheus metrics: `http_request_duration_seconds` by route, `spinedose_jobs` by state (queue depth is
        `state="queued"`), `spinedose_job_duration_seconds`. The job counts span every tenant: with
        `--metrics-token` the scraper must send `Authorization: Bearer <token>`; without one, only a server bound
        to a loopback address exposes them.
      operationId: metrics
      responses:
        '200':
          description: Prometheus text format
          content:
            text/plain:
              schema:
                type: string
        '401':
          description: '`--metrics-token` is set and the request does not carry it'
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '404':
          description: Bound to a non-loopback address without `--metrics-token`
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - {}
      - metrics_token: []
  /readyz:
    get:
      tags:
      - operations
      summary: |-
        Ready: the database answers with every migration applied, and the blob store answers. A load
        balancer takes a node out of rotation on 503.
      operationId: readyz
      responses:
        '200':
          description: Database and blob store answer; every migration is applied
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '503':
          description: 'A component does not answer (`ready: false` names it)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
components:
  schemas:
    ActivityView:
      type: object
      description: 'One activity of a day: a recording''s latest done assessment.'
      required:
      - assessment_id
      - recording_id
      - duration_h
      properties:
        a8_ms2:
          type:
          - number
          - 'null'
          format: double
          description: The assessment's own A(8) (highest axis), m/s².
        activity:
          type:
          - string
          - 'null'
          description: The assessment's `exposure.activity` label, if it was given.
        assessment_id:
          $ref: '#/components/schemas/AssessmentId'
        duration_h:
          type: number
          format: double
          description: 't_d: the assessment''s `exposure.daily_exposure_h`.'
        recording_id:
          $ref: '#/components/schemas/RecordingId'
        s_ed_mpa:
          type:
          - number
          - 'null'
          format: double
          description: The assessment's own S_ed, MPa.
        vdv_ms175:
          type:
          - number
          - 'null'
          format: double
          description: The assessment's own daily VDV (highest axis), m/s^1.75.
    AssessmentId:
      type: string
      format: uuid
    AssessmentInput:
      type: object
      description: Everything an assessment needs beyond the recording, as a client writes it.
      properties:
        exposure:
          $ref: '#/components/schemas/ExposureInput'
        options:
          $ref: '#/components/schemas/OptionsInput'
        source:
          oneOf:
          - $ref: '#/components/schemas/SubjectSources'
            description: |-
              Where each subject and exposure figure came from (request, the operator's profile or the default);
              absent: `request` for the fields given, `default` for the others.
          - type: 'null'
        subject:
          $ref: '#/components/schemas/SubjectInput'
        what_if:
          oneOf:
          - $ref: '#/components/schemas/WhatIfInput'
            description: |-
              Set on a what-if assessment (`POST /api/v1/assessments/{id}/what-if`): the baseline it varies and
              the scenario; absent on every other assessment.
          - type: 'null'
      additionalProperties: false
    AssessmentKind:
      type: string
      description: What an assessment is to the operator's record.
      enum:
      - measured
      - scenario
    AssessmentSummary:
      type: object
      description: |-
        An assessment in a list: what it is, whose, and its headline figures (the report with
        `?include=report`).
      required:
      - id
      - kind
      - status
      - recording_id
      - created_at
      properties:
        a8_ms2:
          type:
          - number
          - 'null'
          format: double
          description: A(8), the highest axis, m/s^2 (null until done, or without an ISO 2631-1 section).
        activity:
          type:
          - string
          - 'null'
          description: '`exposure.activity`, if the request named one.'
        baseline_assessment_id:
          oneOf:
          - $ref: '#/components/schemas/AssessmentId'
            description: A scenario's baseline (null for a measured assessment).
          - type: 'null'
        created_at:
          $ref: '#/components/schemas/Timestamp'
        finished_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
          - type: 'null'
        id:
          $ref: '#/components/schemas/AssessmentId'
        kind:
          $ref: '#/components/schemas/AssessmentKind'
        measured_at:
          type:
          - string
          - 'null'
        operator_id:
          type:
          - string
          - 'null'
          description: The recording's labels.
        r:
          type:
          - number
          - 'null'
          format: double
          description: ISO 2631-5:2004 R at the end of the exposure years.
        recording_id:
          $ref: '#/components/schemas/RecordingId'
        report:
          oneOf:
          - $ref: '#/components/schemas/Report'
            description: The report (with `?include=report`, once done).
          - type: 'null'
        s_ed_mpa:
          type:
          - number
          - 'null'
          format: double
          description: ISO 2631-5:2004 S_ed, MPa.
        status:
          $ref: '#/components/schemas/Status'
        superseded_by:
          oneOf:
          - $ref: '#/components/schemas/AssessmentId'
          - type: 'null'
        vdv_ms175:
          type:
          - number
          - 'null'
          format: double
          description: Daily VDV, the highest axis, m/s^1.75.
        vehicle_id:
          type:
          - string
          - 'null'
    AssessmentView:
      type: object
      description: An assessment and, when done, its report.
      required:
      - id
      - recording_id
      - status
      - progress
      - attempts
      - created_at
      - request
      - kind
      properties:
        attempts:
          type: integer
          format: int64
        baseline_assessment_id:
          oneOf:
          - $ref: '#/components/schemas/AssessmentId'
            description: The assessment a what-if varies (`POST /api/v1/assessments/{id}/what-if`); absent otherwise.
          - type: 'null'
        created_at:
          $ref: '#/components/schemas/Timestamp'
        error:
          oneOf:
          - $ref: '#/components/schemas/Problem'
            description: Why the assessment failed.
          - type: 'null'
        finished_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
          - type: 'null'
        id:
          $ref: '#/components/schemas/AssessmentId'
        kind:
          $ref: '#/components/schemas/AssessmentKind'
          description: |-
            `measured`, or `scenario` for a what-if: only measured assessments count in an operator's days,
            working life, fleet figures, PDFs and day webhooks.
        progress:
          type: number
          format: double
          description: 0..1.
        recording_id:
          $ref: '#/components/schemas/RecordingId'
        report:
          oneOf:
          - $ref: '#/components/schemas/Report'
            description: The report when status is done (the same object `spinedose analyze` prints).
          - type: 'null'
        request:
          $ref: '#/components/schemas/AssessmentInput'
          description: |-
            The request with every default written out; `source` says where each subject and exposure
            figure came from (the request, the recording's operator or the default).
        started_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
          - type: 'null'
        status:
          $ref: '#/components/schemas/Status'
        superseded_by:
          oneOf:
          - $ref: '#/components/schemas/AssessmentId'
            description: |-
              For a measured assessment: the next done measured assessment of the same recording, which
              replaced it in the operator's record (null while this one is the current one, and for scenarios).
          - type: 'null'
    AuditAction:
      type: string
      description: What was done.
      enum:
      - key_created
      - key_revoked
      - recording_deleted
      - recording_erased
      - operator_deleted
      - operator_erased
      - days_exported
      - report_exported
      - operator_report_exported
      - assessment_deleted
      - assessment_erased
    AuditEvent:
      type: object
      description: One audit event.
      required:
      - id
      - at
      - action
      - target_id
      properties:
        action:
          $ref: '#/components/schemas/AuditAction'
        actor_key_id:
          oneOf:
          - $ref: '#/components/schemas/KeyId'
            description: The API key that acted; absent for the command line (`spinedose keys`).
          - type: 'null'
        at:
          $ref: '#/components/schemas/Timestamp'
        id:
          $ref: '#/components/schemas/AuditId'
        target_id:
          type: string
          description: The id of the key, recording or operator acted on.
    AuditId:
      type: string
      format: uuid
    Axis:
      type: string
      description: 'ISO 2631-1 basicentric seat axes: x fore-aft, y lateral, z vertical (positive up).'
      enum:
      - x
      - y
      - z
    AxisDose:
      type: object
      description: One axis' peaks and doses.
      required:
      - peaks
      - dose_ms2
      - daily_dose_ms2
      - max_peak_ms2
      properties:
        daily_dose_ms2:
          type: number
          format: double
          description: D_kd = D_k (t_d/t_m)^(1/6), m/s².
        dose_ms2:
          type: number
          format: double
          description: D_k over the measured period t_m, m/s².
        max_peak_ms2:
          type: number
          format: double
          description: The largest peak A_ik, m/s² (0 without peaks).
        peaks:
          type: integer
          format: int64
          description: Number of peaks A_ik (half cycles counted by the peak rule).
          minimum: 0
    AxisDoses:
      type: object
      description: Schema-only mirror of `Xyz<AxisDose>` (Xyz itself has no schema).
      required:
      - x
      - y
      - z
      properties:
        x:
          $ref: '#/components/schemas/AxisDose'
        y:
          $ref: '#/components/schemas/AxisDose'
        z:
          $ref: '#/components/schemas/AxisDose'
    Basis:
      type: string
      description: Where a year's S̄ comes from.
      enum:
      - recorded
      - assumed
      - projected
    BodySummary:
      type: object
      description: One body's absolute (dynamic, z up) acceleration extremes.
      required:
      - name
      - acceleration_ms2
      properties:
        acceleration_ms2:
          $ref: '#/components/schemas/Extremes'
        name:
          type: string
    Change:
      type: object
      description: One figure of a comparison.
      properties:
        baseline:
          type:
          - number
          - 'null'
          format: double
        change_percent:
          type:
          - number
          - 'null'
          format: double
          description: 100 · (scenario − baseline) / baseline; null when either is missing or the baseline is 0.
        scenario:
          type:
          - number
          - 'null'
          format: double
    Class:
      type: string
      description: Where an exposure stands against a profile's action and limit values.
      enum:
      - below_action
      - above_action
      - above_limit
    Comparison:
      type: object
      description: 'The report''s `comparison` section: a scenario''s headline figures beside its baseline''s.'
      required:
      - scenario
      - a8_ms2
      - vdv_ms175
      - s_ed_mpa
      - r
      - l5s1_force_max_n
      - irf_max_percent
      properties:
        a8_ms2:
          $ref: '#/components/schemas/Change'
          description: Daily A(8), highest axis (ISO 2631-1 / 2002/44/EC), m/s².
        irf_max_percent:
          $ref: '#/components/schemas/Change'
          description: The model route's maximum Injury Risk Factor, %.
        l5s1_force_max_n:
          $ref: '#/components/schemas/Change'
          description: The spine model's maximum L5/S1 compression force, N.
        r:
          $ref: '#/components/schemas/Change'
          description: ISO 2631-5:2004 R at the end of the working life.
        s_ed_mpa:
          $ref: '#/components/schemas/Change'
          description: ISO 2631-5:2004 S_ed, MPa.
        scenario:
          type: string
          description: What the scenario changed, in words.
        vdv_ms175:
          $ref: '#/components/schemas/Change'
          description: Daily VDV, highest axis, m/s^1.75.
    ComplexPole:
      type: object
      description: A complex-conjugate pole pair s = −ζω_n ± jω_n√(1−ζ²).
      required:
      - f_n_hz
      - zeta
      properties:
        f_n_hz:
          type: number
          format: double
          description: f_n = |s| / 2π, Hz.
        zeta:
          type: number
          format: double
          description: ζ = −Re(s) / |s|.
    ComponentState:
      type: object
      description: One component's state in `/readyz`.
      required:
      - backend
      - ready
      properties:
        backend:
          type: string
          description: '`sqlite` or `postgres` for the database; the URL (without credentials) for the blob store.'
        error:
          type:
          - string
          - 'null'
          description: Why not, when not.
        ready:
          type: boolean
    Conventions:
      type: object
      description: How the result was obtained; the fields marked "set by the caller" describe steps done before `evaluate`.
      required:
      - peak_rule
      - sampling_rate_hz
      - coefficients
      - initial_state
      - dose_scaling
      properties:
        coefficients:
          type: string
          description: Which model coefficients were used and where they come from.
        dose_scaling:
          type: string
          description: How t_m is counted and how the axes are combined.
        gravity_removal:
          type:
          - string
          - 'null'
          description: Gravity/DC removal applied before resampling (set by the caller; `evaluate` cannot see it).
        initial_state:
          type: string
          description: Initial state of the z network and the x/y filters.
        peak_rule:
          type: string
          description: The half-cycle peak rule ([`PEAK_RULE`]).
        resampler:
          type:
          - string
          - 'null'
          description: Resampler that brought the record to 160 Hz (set by the caller).
        sampling_rate_hz:
          type: number
          format: double
          description: Rate of the lumbar models, Hz (always 160).
    Conventions2018:
      type: object
      description: |-
        How the section was obtained; the fields marked "set by the caller" describe steps done before
        [`evaluate`](super::evaluate), which cannot see them.
      required:
      - peak_rule
      - sampling_rate_hz
      - transfer_function
      - initial_state
      - dose_scaling
      - measured_s
      - daily_exposure_s
      - year_ages
      - regime_rule
      - max_abs_seat_z_ms2
      - seat_contact_lost
      - r_risk_rule
      properties:
        daily_exposure_s:
          type: number
          format: double
          description: t_d, the daily exposure D_zd is scaled to, s.
        dose_scaling:
          type: string
          description: How t_m and t_d enter D_zd.
        gravity_removal:
          type:
          - string
          - 'null'
          description: DC/gravity removal applied to the seat signal (set by the caller; H passes 0 Hz with gain 1).
        initial_state:
          type: string
          description: Initial state of the filter and the record's ends.
        max_abs_seat_z_ms2:
          type: number
          format: double
          description: The largest |a_z| of the seat signal given, m/s² (the regime's peak criterion).
        measured_s:
          type: number
          format: double
          description: t_m = N / f_s, the measured duration D_z was computed over, s.
        peak_rule:
          type: string
          description: The half-cycle peak rule ([`PEAK_RULE`](super::PEAK_RULE)).
        r_risk_rule:
          type: string
          description: The rule of `r_risk` ([`R_RISK_RULE`](super::R_RISK_RULE)).
        regime_rule:
          type: string
          description: The clause 4 regime rule ([`REGIME_RULE`](super::REGIME_RULE)).
        resampler:
          type:
          - string
          - 'null'
          description: Resampling applied before, if any (set by the caller).
        sampling_rate_hz:
          type: number
          format: double
          description: 'Rate the spinal response was computed at: the record''s own, Hz.'
        seat_contact_lost:
          type: boolean
          description: The contact-lost flag the caller passed (the spine model's).
        transfer_function:
          type: string
          description: How H(jω) was realised in the time domain, and its error bound.
        year_ages:
          type: string
          description: The ages at which S_u,i is taken.
    CreatedWebhookView:
      type: object
      description: 'A created webhook, with the secret its deliveries are signed with: shown this once.'
      required:
      - id
      - url
      - events
      - created_at
      - secret
      properties:
        created_at:
          $ref: '#/components/schemas/Timestamp'
        events:
          type: array
          items:
            $ref: '#/components/schemas/EventType'
        id:
          $ref: '#/components/schemas/WebhookId'
        secret:
          type: string
          description: |-
            `whsec_` and the base64 of 32 random bytes: the Standard Webhooks signing secret. Keep it; it is
            not shown again.
        url:
          type: string
    CurvePoint:
      type: object
      description: One point of the IRF-vs-acceleration curve.
      required:
      - acceleration_ms2
      - percent
      properties:
        acceleration_ms2:
          type: number
          format: double
        percent:
          type: number
          format: double
    DayView:
      type: object
      description: An operator's day (UTC date of its recordings' `measured_at`), combined per DESIGN.md.
      required:
      - date
      - duration_h
      - activities
      properties:
        a8_axes_ms2:
          oneOf:
          - $ref: '#/components/schemas/Xyz_f64'
            description: A_j(8) = √(Σ_i A_j,i(8)²) per axis, m/s² (null when an activity has no ISO 2631-1 section).
          - type: 'null'
        a8_axis:
          oneOf:
          - $ref: '#/components/schemas/Axis'
          - type: 'null'
        a8_ms2:
          type:
          - number
          - 'null'
          format: double
          description: 'The day''s A(8): the highest axis.'
        activities:
          type: array
          items:
            $ref: '#/components/schemas/ActivityView'
        daily_dose_ms2:
          oneOf:
          - $ref: '#/components/schemas/Xyz_f64'
            description: |-
              D_kd = [Σ_i D_k,i⁶ t_d,i / t_m,i]^(1/6) per axis, m/s² (null when an activity has no ISO 2631-5
              section).
          - type: 'null'
        date:
          type: string
          description: YYYY-MM-DD.
        duration_h:
          type: number
          format: double
          description: Σ t_d, h.
        eu_2002_44:
          oneOf:
          - $ref: '#/components/schemas/Eu2002_44'
            description: Directive 2002/44/EC classes of the day's A(8) and VDV.
          - type: 'null'
        hse_points:
          type:
          - number
          - 'null'
          format: double
          description: HSE points summed per axis, the highest axis.
        s_ed_mpa:
          type:
          - number
          - 'null'
          format: double
          description: ISO 2631-5:2004 S_ed from the day's D_kd, MPa.
        vdv_axes_ms175:
          oneOf:
          - $ref: '#/components/schemas/Xyz_f64'
            description: VDV_j = (Σ_i VDV_j,i⁴)^¼ per axis, m/s^1.75.
          - type: 'null'
        vdv_axis:
          oneOf:
          - $ref: '#/components/schemas/Axis'
          - type: 'null'
        vdv_ms175:
          type:
          - number
          - 'null'
          format: double
    DefaultAndFitted:
      type: object
      description: A figure with the default model and with the model fitted to the person.
      properties:
        default:
          type:
          - number
          - 'null'
          format: double
        fitted:
          type:
          - number
          - 'null'
          format: double
    DeliveryId:
      type: string
      format: uuid
    DeliveryStatus:
      type: string
      description: Where a delivery is.
      enum:
      - pending
      - delivered
      - failed
    DeliveryView:
      type: object
      description: 'One delivery: an event for this webhook, with every attempt''s outcome summed up.'
      required:
      - id
      - message_id
      - event_type
      - status
      - attempts
      - created_at
      properties:
        attempts:
          type: integer
          format: int64
          description: Requests made so far.
        created_at:
          $ref: '#/components/schemas/Timestamp'
          description: When the event happened.
        event_type:
          $ref: '#/components/schemas/EventType'
        finished_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
            description: When it was delivered or given up.
          - type: 'null'
        id:
          $ref: '#/components/schemas/DeliveryId'
        last_attempt_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
          - type: 'null'
        last_error:
          type:
          - string
          - 'null'
          description: Why the last attempt did not deliver (none once delivered).
        last_status_code:
          type:
          - integer
          - 'null'
          format: int64
          description: The HTTP status of the last answer (none when the last attempt got no answer).
        message_id:
          type: string
          description: 'The `webhook-id` header of every attempt (`msg_…`): a receiver drops a repeat by it.'
        next_attempt_at:
          oneOf:
          - $ref: '#/components/schemas/Timestamp'
            description: When the next attempt is due (pending deliveries only).
          - type: 'null'
        status:
          $ref: '#/components/schemas/DeliveryStatus'
    Edition:
      type: string
      description: The edition the result follows; serialises as `"2004"`.
      enum:
      - '2004'
    Edition2018:
      type: string
      description: The edition the section follows; serialises as `"2018"`.
      enum:
      - '2018'
    Eu2002_44:
      type: object
      description: Directive 2002/44/EC classes (strict >) under the report's profile.
      required:
      - a8
      - vdv
      properties:
        a8:
          $ref: '#/components/schemas/Class'
        vdv:
          $ref: '#/components/schemas/Class'
    EventType:
      type: string
      description: What a webhook can be subscribed to.
      enum:
      - assessment.done
      - assessment.failed
      - operator.day_above_action
      - operator.day_above_limit
    ExposureInput:
      type: object
      description: The optional, unvalidated form used by the API body and CLI flags (every field defaults as in the CLI).
      properties:
        activity:
          type:
          - string
          - 'null'
          description: |-
            What this recording stands for in the operator's day ("loader", "haul truck"): 1–100 characters,
            no control characters. A label only: it changes no figure.
          maxLength: 100
          minLength: 1
        age_start_years:
          type:
          - number
          - 'null'
          format: double
          description: 'b, years: 0 to 98, and b + n below 98.5 [default: 20].'
          maximum: 98
          minimum: 0
        daily_exposure_h:
          type:
          - number
          - 'null'
          format: double
          description: 't_d, hours: above 0, at most 24 [default: 8].'
          maximum: 24
          exclusiveMinimum: 0
        days_per_year:
          type:
          - number
          - 'null'
          format: double
          description: 'N, days a year: above 0, at most 366 [default: 240].'
          maximum: 366
          exclusiveMinimum: 0
        exposure_years:
          type:
          - number
          - 'null'
          format: double
          description: 'n, whole years: 1 to 98, and b + n below 98.5 [default: 45].'
          multipleOf: 1
          maximum: 98
          minimum: 1
      additionalProperties: false
    ExposureSection:
      type: object
      description: The exposure and subject the figures assume (every default filled in).
      required:
      - daily_exposure_h
      - days_per_year
      - age_start_years
      - exposure_years
      - age_years
      - body_mass_kg
      - sex
      properties:
        activity:
          type:
          - string
          - 'null'
          description: '`exposure.activity` as given (absent when none was).'
        age_start_years:
          type: number
          format: double
        age_years:
          type: number
          format: double
        body_mass_kg:
          type: number
          format: double
        daily_exposure_h:
          type: number
          format: double
        days_per_year:
          type: number
          format: double
        exposure_years:
          type: integer
          format: int32
          minimum: 0
        sex:
          $ref: '#/components/schemas/Sex'
    Extremes:
      type: object
      description: Maximum and minimum of a signal.
      required:
      - max
      - min
      properties:
        max:
          type: number
          format: double
        min:
          type: number
          format: double
    FileBytes:
      type: string
      format: binary
      description: A file's bytes, unchanged.
    ForceSummary:
      type: object
      description: Extremes of a total force over the record.
      required:
      - static
      - max
      - min
      - t_max_s
      - t_min_s
      properties:
        max:
          type: number
          format: double
        min:
          type: number
          format: double
        static:
          type: number
          format: double
          description: The static part g·Σ m_i of the bodies the element carries, N.
        t_max_s:
          type: number
          format: double
          description: Time of the maximum (first occurrence), s from the first sample.
        t_min_s:
          type: number
          format: double
          description: Time of the minimum (first occurrence), s.
    Format:
      type: string
      description: Layout of an uploaded file.
      enum:
      - csv
      - json
      - raw-f32le
      - wav
    GravityRemoval:
      type: string
      description: What to subtract before the assessments (`--gravity-removal mean|none`).
      enum:
      - mean
      - none
    HeadTransmissibilityPoint:
      type: object
      description: One frequency of the measured and modelled seat-to-head transmissibility.
      required:
      - f_hz
      - measured
      - model
      - coherence
      properties:
        coherence:
          type: number
          format: double
          description: Coherence γ² of the measured estimate, 0–1.
        f_hz:
          type: number
          format: double
        measured:
          type: number
          format: double
          description: '|H1| seat → measured head.'
        model:
          type: number
          format: double
          description: The model's |T_3| (seat to head/neck).
    HeadValidationReport:
      type: object
      description: The report's `validation.head_z` section.
      required:
      - rms_measured_ms2
      - rms_predicted_ms2
      - rms_error_ms2
      - correlation
      - peak_measured_ms2
      - peak_predicted_ms2
      - transmissibility
      - largest_shock_s
      properties:
        correlation:
          type: number
          format: double
          description: Pearson correlation of measured and predicted, −1 to 1.
        largest_shock_s:
          type: number
          format: double
          description: Time of the largest |measured| sample from the record's start, s.
        peak_measured_ms2:
          type: number
          format: double
          description: max |measured − mean|, m/s².
        peak_predicted_ms2:
          type: number
          format: double
          description: max |predicted − mean|, m/s².
        rms_error_ms2:
          type: number
          format: double
          description: r.m.s. of measured − predicted, mean removed, m/s².
        rms_measured_ms2:
          type: number
          format: double
          description: r.m.s. of the measured head z acceleration, mean removed, m/s².
        rms_predicted_ms2:
          type: number
          format: double
          description: r.m.s. of the model's head/neck acceleration, mean removed, m/s².
        transmissibility:
          type: array
          items:
            $ref: '#/components/schemas/HeadTransmissibilityPoint'
          description: Seat-to-head |H1| measured beside the model's |T_3|, 0.5–20 Hz.
    HealthGuidance:
      type: object
      description: Where the daily values sit against the ISO 2631-1 Annex B caution zone (guidance, not a limit).
      required:
      - zone
      - a8
      - vdv
      properties:
        a8:
          $ref: '#/components/schemas/ZonePosition'
        vdv:
          $ref: '#/components/schemas/ZonePosition'
        zone:
          $ref: '#/components/schemas/HealthGuidanceZone'
    HealthGuidanceZone:
      type: object
      description: |-
        ISO 2631-1:1997 Annex B.3 health guidance caution zone for 8 h daily exposure (informative).

        Guidance, not a limit: below the zone health effects have not been clearly documented, within it caution
        is advised, above it health risks are likely. Bounds differ between readings of Figure B.1
        (0.43–0.87 m/s² and 8.5–17 m/s^1.75 here), so they are configuration.
      required:
      - label
      - a8_lower_ms2
      - a8_upper_ms2
      - vdv_lower_ms175
      - vdv_upper_ms175
      properties:
        a8_lower_ms2:
          type: number
          format: double
        a8_upper_ms2:
          type: number
          format: double
        label:
          type: string
        vdv_lower_ms175:
          type: number
          format: double
        vdv_upper_ms175:
          type: number
          format: double
    InputSection:
      type: object
      description: 'What was analysed: the recording as read, and what conditioning did to it.'
      required:
      - sample_rate_hz
      - samples
      - duration_s
      - offsets_removed_ms2
      - gravity_removal
      - warnings
      properties:
        duration_s:
          type: number
          format: double
          description: t_m = N / f_s.
        gravity_detected:
          oneOf:
          - $ref: '#/components/schemas/Axis'
            description: The axis whose mean is about ±1 g, if any (a DC-coupled sensor), whatever `gravity_removal` is.
          - type: 'null'
        gravity_removal:
          $ref: '#/components/schemas/GravityRemoval'
        offsets_removed_ms2:
          $ref: '#/components/schemas/Xyz_f64'
          description: The per-axis mean that was subtracted (≈ +9.81 on z for a DC-coupled sensor); zeros with `none`.
        sample_rate_hz:
          type: number
          format: double
          description: f_s of the recording as read (before any resampling for ISO 2631-5).
        samples:
          type: integer
          format: int64
          description: N per axis.
          minimum: 0
        warnings:
          type: array
          items:
            $ref: '#/components/schemas/Warning'
    Integrator:
      type: string
      description: Time integration scheme.
      enum:
      - rk4
      - exact
    IrfReport:
      type: object
      description: The report's `irf` section.
      required:
      - sigma_u_mpa
      - density_g_cm3
      - age_years
      - disc_area_mm2
      - posture_deg
      - seat
      - assumptions
      properties:
        age_years:
          type: number
          format: double
        assumptions:
          type: array
          items:
            type: string
        density_g_cm3:
          type: number
          format: double
        disc_area_mm2:
          type: number
          format: double
        model:
          oneOf:
          - $ref: '#/components/schemas/ModelRouteReport'
            description: None when no L5/S1 force series was given.
          - type: 'null'
        posture_deg:
          type: number
          format: double
        seat:
          $ref: '#/components/schemas/SeatRoute'
        sigma_u_mpa:
          type: number
          format: double
    Iso2631_1Report:
      type: object
      description: The report's `iso2631_1` section.
      required:
      - axes
      - a8_ms2
      - a8_axis
      - vdv_daily_ms175
      - vdv_axis
      - vector_sum_ms2
      - hse_points
      - eu_2002_44
      - profile
      - thresholds
      - health_guidance
      - additional_methods
      - measured_s
      - exposure_s
      properties:
        a8_axis:
          type: string
        a8_ms2:
          type: number
          format: double
          description: 'Daily A(8): the highest axis A_j(8) (k included).'
        additional_methods:
          type: boolean
          description: Any axis calls for the additional methods.
        axes:
          type: object
        eu_2002_44:
          $ref: '#/components/schemas/Eu2002_44'
        exposure_s:
          type: number
          format: double
          description: T_exp, the daily exposure time.
        health_guidance:
          $ref: '#/components/schemas/HealthGuidance'
        hse_points:
          type: number
          format: double
          description: HSE exposure points of the daily A(8).
        measured_s:
          type: number
          format: double
          description: T_meas = N / f_s.
        profile:
          type: string
          description: Name of the threshold profile used (`eu`, `de`).
        thresholds:
          $ref: '#/components/schemas/LimitProfile'
          description: The thresholds used.
        vdv_axis:
          type: string
        vdv_daily_ms175:
          type: number
          format: double
          description: 'Daily VDV: the highest axis (k included).'
        vector_sum_ms2:
          type: number
          format: double
          description: 'a_v = (Σ k_j² a_wj²)^½ with k = (1.4, 1.4, 1.0): informative only, never used for A(8).'
    Iso2631_5Report:
      type: object
      description: The report's `iso2631_5` section.
      required:
      - edition
      - axes
      - s_ed_mpa
      - s_ed_risk
      - r
      - r_risk
      - r_by_year
      - measured_s
      - daily_exposure_s
      - conventions
      properties:
        axes:
          $ref: '#/components/schemas/AxisDoses'
        conventions:
          $ref: '#/components/schemas/Conventions'
        daily_exposure_s:
          type: number
          format: double
          description: 't_d: the daily exposure the doses were scaled to, s.'
        edition:
          $ref: '#/components/schemas/Edition'
        measured_s:
          type: number
          format: double
          description: 't_m: the measured duration the doses were computed over, s.'
        r:
          type: number
          format: double
          description: R at the end of the working life.
        r_by_year:
          type: array
          items:
            $ref: '#/components/schemas/YearR'
        r_risk:
          $ref: '#/components/schemas/Risk'
        s_ed_mpa:
          type: number
          format: double
          description: S_ed, MPa.
        s_ed_risk:
          $ref: '#/components/schemas/Risk'
    Iso2631_5_2018Report:
      type: object
      description: |-
        The report's `iso2631_5_2018` section.

        `regime_note` is a top-level field (not inside `conventions`) because it qualifies the result itself: it
        is the clause 4 statement a less severe record must carry, and null for a severe one.
      required:
      - edition
      - regime
      - sex
      - peaks
      - d_z_ms2
      - d_zd_ms2
      - s_d_mpa
      - s_stat_mpa
      - r
      - r_risk
      - p_injury
      - r_by_year
      - conventions
      - constants_source
      properties:
        constants_source:
          type: string
          description: Where the constants come from (`Constants2018::source`).
        conventions:
          $ref: '#/components/schemas/Conventions2018'
        d_z_ms2:
          type: number
          format: double
          description: 'Clause 5.3: D_z = 1.07 (Σ A_z,i⁶)^(1/6) over t_m, m/s².'
        d_zd_ms2:
          type: number
          format: double
          description: 'Clause 5.3: D_zd = D_z (t_d/t_m)^(1/6), m/s².'
        edition:
          $ref: '#/components/schemas/Edition2018'
        p_injury:
          type: number
          format: double
          description: 'Annex C: P(R) = 1 − exp(−(R/α)^β), a probability in [0, 1].'
        peaks:
          type: integer
          format: int64
          description: Number of positive peaks A_z,i (half cycles counted by the peak rule).
          minimum: 0
        r:
          type: number
          format: double
          description: 'Annex C: R at the end of the working life.'
        r_by_year:
          type: array
          items:
            $ref: '#/components/schemas/YearR2018'
          description: R and P after each year of exposure.
        r_risk:
          $ref: '#/components/schemas/Risk2018'
          description: Class of `p_injury` (see [`Risk2018`]).
        regime:
          $ref: '#/components/schemas/Regime'
          description: ISO 2631-5:2018 clause 4 regime.
        regime_note:
          type:
          - string
          - 'null'
          description: |-
            For the less severe regime: the standard refers it to Annex A; clause 5 was applied as an
            approximation. Null when severe.
        s_d_mpa:
          type: number
          format: double
          description: 'Annex C: S_d = m_z D_zd, MPa.'
        s_stat_mpa:
          type: number
          format: double
          description: 'Annex C: S_stat = m_z · 9.81, MPa.'
        sex:
          $ref: '#/components/schemas/Sex'
          description: The Annex C reference subject.
    KeyId:
      type: string
      format: uuid
    Labels:
      type: object
      description: Labels a client attaches to a recording.
      properties:
        measured_at:
          type:
          - string
          - 'null'
          description: |-
            When the recording was measured (RFC 3339 or free text, as the client sent it, or the first
            sample's time when the file's time column is absolute and the client sent none).
        measured_at_source:
          oneOf:
          - $ref: '#/components/schemas/MeasuredAtSource'
            description: 'Where `measured_at` came from: `request` (the upload or a PATCH) or `file`; null when undated.'
          - type: 'null'
        operator_id:
          type:
          - string
          - 'null'
        vehicle_id:
          type:
          - string
          - 'null'
    Last30Days:
      type: object
      description: An operator's recorded days in the last 30 days (today included, UTC).
      required:
      - from
      - to
      - days
      properties:
        days:
          type: integer
          format: int32
          description: Recorded days in the window.
          minimum: 0
        from:
          type: string
          description: First day of the window, YYYY-MM-DD.
        max_a8_class:
          oneOf:
          - $ref: '#/components/schemas/Class'
            description: That day's Directive 2002/44/EC A(8) class.
          - type: 'null'
        max_a8_ms2:
          type:
          - number
          - 'null'
          format: double
          description: The highest daily A(8), m/s² (null without an ISO 2631-1 figure in the window).
        max_s_ed_mpa:
          type:
          - number
          - 'null'
          format: double
          description: The highest daily S_ed, MPa.
        max_vdv_class:
          oneOf:
          - $ref: '#/components/schemas/Class'
            description: That day's Directive 2002/44/EC VDV class.
          - type: 'null'
        max_vdv_ms175:
          type:
          - number
          - 'null'
          format: double
          description: The highest daily VDV, m/s^1.75.
        s_ed_mpa:
          type:
          - number
          - 'null'
          format: double
          description: 'S̄ = (mean of the days'' S_ed⁶)^(1/6), MPa: the daily dose the working life carries forward.'
        to:
          type: string
          description: Last day of the window (today), YYYY-MM-DD.
    LimitProfile:
      type: object
      description: Named exposure action and limit values per axis (A(8) in m/s², VDV in m/s^1.75).
      required:
      - name
      - source
      - a8_action_ms2
      - a8_limit_ms2
      - vdv_action_ms175
      - vdv_limit_ms175
      properties:
        a8_action_ms2:
          type: object
        a8_limit_ms2:
          type: object
        name:
          type: string
          description: The profile's name as accepted by [`std::str::FromStr`] (`eu`, `de`).
        source:
          type: string
          description: Where the values come from.
        vdv_action_ms175:
          type: object
        vdv_limit_ms175:
          type: object
    Limits:
      type: string
      description: The threshold profile of the daily exposure classes, by name.
      enum:
      - eu
      - de
    MassScaling:
      type: string
      description: How the model follows a body mass other than the set's nominal one.
      enum:
      - proportional
      - masses-only
    MeasuredAtSource:
      type: string
      description: Where a recording's `measured_at` came from.
      enum:
      - request
      - file
    ModelFitReport:
      type: object
      description: The report of a fit (the fitted set itself is returned beside it).
      required:
      - stiffness_scale
      - damping_scale
      - residual_before
      - residual_after
      - points
      - converged
      properties:
        converged:
          type: boolean
        damping_scale:
          type: number
          format: double
          description: 's_c: every c_i of the given set multiplied by this.'
        points:
          type: integer
          description: Bins used (0.5–20 Hz, γ² ≥ 0.5).
          minimum: 0
        residual_after:
          type: number
          format: double
          description: The same with the fitted set.
        residual_before:
          type: number
          format: double
          description: Weighted r.m.s. of |T_measured| − |T_model| with the given set.
        stiffness_scale:
          type: number
          format: double
          description: 's_k: every k_i of the given set multiplied by this.'
    ModelFitSection:
      type: object
      description: |-
        The report's `model_fit` section (asked with `options.fit_model`): the stiffness and damping scale
        factors that best reproduce the measured seat-to-head transmissibility, and the model-based figures
        with the fitted model beside the default ones. ISO 2631-1 and ISO 2631-5 do not use the model, so
        they do not change.
      required:
      - fit
      - l5s1_force_max_n
      - irf_max_percent
      - head_rms_error_ms2
      properties:
        fit:
          $ref: '#/components/schemas/ModelFitReport'
        head_rms_error_ms2:
          $ref: '#/components/schemas/DefaultAndFitted'
          description: The r.m.s. error of the predicted head acceleration against the measured one, m/s².
        irf_max_percent:
          $ref: '#/components/schemas/DefaultAndFitted'
          description: The model route's maximum IRF, %.
        l5s1_force_max_n:
          $ref: '#/components/schemas/DefaultAndFitted'
          description: The maximum L5/S1 compression force, N.
    ModelRouteReport:
      type: object
      description: 'The model route: the 4-body model''s total L5/S1 force as stress.'
      required:
      - max_stress_mpa
      - max_percent
      - peaks_above_30
      - time_above_30_s
      - static_stress_mpa
      properties:
        max_percent:
          type: number
          format: double
        max_stress_mpa:
          type: number
          format: double
        peaks_above_30:
          type: integer
          format: int64
          description: |-
            Excursions above IRF 30 %: each run of consecutive samples above the limit counts once, so ripple
            on one shock is one peak.
          minimum: 0
        static_stress_mpa:
          type: number
          format: double
          description: σ of the static force alone (the silent-record value), MPa.
        time_above_30_s:
          type: number
          format: double
    NewAssessment:
      type: object
      description: |-
        What to assess: a stored recording and, all optional with the CLI's defaults, the exposure, the subject
        and the options (`spinedose analyze`'s flags in snake_case, with the same value spellings).
      required:
      - recording_id
      properties:
        exposure:
          $ref: '#/components/schemas/ExposureInput'
        gravity_removal:
          oneOf:
          - $ref: '#/components/schemas/GravityRemoval'
            description: 'Deprecated: round 1''s place for `options.gravity_removal` (still read; both given must agree).'
          - type: 'null'
        options:
          $ref: '#/components/schemas/OptionsInput'
        recording_id:
          $ref: '#/components/schemas/RecordingId'
        subject:
          $ref: '#/components/schemas/SubjectInput'
      additionalProperties: false
    NewOperator:
      type: object
      description: 'A new operator: `external_id` and, all optional, its profile.'
      required:
      - external_id
      properties:
        birth_year:
          type:
          - integer
          - 'null'
          format: int32
          description: 1900 to the current year.
          minimum: 1900
        body_mass_kg:
          type:
          - number
          - 'null'
          format: double
          description: 30 to 250 kg.
          maximum: 250
          minimum: 30
        days_per_year:
          type:
          - integer
          - 'null'
          format: int32
          description: 1 to 366 (default 240).
          maximum: 366
          minimum: 1
        display_name:
          type:
          - string
          - 'null'
          description: At most 200 characters without control characters.
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
        exposure_start_year:
          type:
          - integer
          - 'null'
          format: int32
          description: 1900 to the current year, not before `birth_year`.
          minimum: 1900
        external_id:
          type: string
          description: 1 to 200 characters without control characters; unique per tenant.
          maxLength: 200
          minLength: 1
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
        retirement_age:
          type:
          - integer
          - 'null'
          format: int32
          description: 1 to 98 years (default 65).
          maximum: 98
          minimum: 1
        sex:
          oneOf:
          - $ref: '#/components/schemas/Sex'
            description: '`male` or `female`.'
          - type: 'null'
      additionalProperties: false
    NewWebhook:
      type: object
      description: A new webhook.
      required:
      - url
      - events
      properties:
        events:
          type: array
          items:
            $ref: '#/components/schemas/EventType'
          description: 'The event types to deliver: one or more.'
          minItems: 1
        url:
          type: string
          format: uri
          description: |-
            Where deliveries are POSTed: an absolute `https` URL (`http` is accepted, for a receiver inside a
            network the tenant trusts: the events then travel unencrypted), at most 2048 characters, without
            credentials. Private, loopback and link-local targets are refused unless the server runs with
            `--webhook-allow-private`.
          maxLength: 2048
      additionalProperties: false
    OperatorId:
      type: string
      format: uuid
    OperatorPatch:
      type: object
      description: |-
        A JSON merge patch of an operator's profile: an absent field is unchanged, `null` clears it (back to
        the default for `retirement_age` and `days_per_year`). `external_id` does not change.
      properties:
        birth_year:
          type:
          - integer
          - 'null'
          format: int32
          minimum: 1900
        body_mass_kg:
          type:
          - number
          - 'null'
          format: double
          maximum: 250
          minimum: 30
        days_per_year:
          type:
          - integer
          - 'null'
          format: int32
          maximum: 366
          minimum: 1
        display_name:
          type:
          - string
          - 'null'
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
        exposure_start_year:
          type:
          - integer
          - 'null'
          format: int32
          minimum: 1900
        retirement_age:
          type:
          - integer
          - 'null'
          format: int32
          maximum: 98
          minimum: 1
        sex:
          oneOf:
          - $ref: '#/components/schemas/Sex'
          - type: 'null'
      additionalProperties: false
    OperatorView:
      type: object
      description: An operator as the API shows it.
      required:
      - id
      - external_id
      - retirement_age
      - days_per_year
      - created_at
      - undated_recordings
      - profile_mismatches
      - warnings
      properties:
        birth_year:
          type:
          - integer
          - 'null'
          format: int32
        body_mass_kg:
          type:
          - number
          - 'null'
          format: double
        created_at:
          $ref: '#/components/schemas/Timestamp'
        days_per_year:
          type: integer
          format: int32
          minimum: 0
        display_name:
          type:
          - string
          - 'null'
        exposure_start_year:
          type:
          - integer
          - 'null'
          format: int32
        external_id:
          type: string
          description: The `operator_id` label of this operator's recordings.
        figures_problem:
          type:
          - string
          - 'null'
          description: Why the figures are missing when a stored day cannot be combined (e.g. more than 24 h).
        id:
          $ref: '#/components/schemas/OperatorId'
        last_30_days:
          oneOf:
          - $ref: '#/components/schemas/Last30Days'
            description: The recorded days of the last 30 (today included, UTC); null when `figures_problem` says why.
          - type: 'null'
        profile_mismatches:
          type: array
          items:
            $ref: '#/components/schemas/ProfileMismatch'
          description: |-
            Current assessments whose subject the profile no longer gives (the profile changed since):
            re-assessing the recording (`POST /api/v1/assessments {recording_id}`) makes them follow it.
        r_at_retirement:
          type:
          - number
          - 'null'
          format: double
          description: ISO 2631-5:2004 R through the retirement year (null without `birth_year` or a day with S_ed).
        r_risk:
          oneOf:
          - $ref: '#/components/schemas/Risk'
            description: 'The 2004 class of `r_at_retirement`: low (< 0.8), moderate, high (> 1.2).'
          - type: 'null'
        retirement_age:
          type: integer
          format: int32
          minimum: 0
        sex:
          oneOf:
          - $ref: '#/components/schemas/Sex'
          - type: 'null'
        undated_recordings:
          type: array
          items:
            $ref: '#/components/schemas/UndatedRecording'
          description: |-
            Recordings whose `measured_at` names no day: they count in no day until dated
            (`PATCH /api/v1/recordings/{id}`).
        warnings:
          type: array
          items:
            $ref: '#/components/schemas/Warning'
          description: '`undated_recordings` while there are any, saying how to date them.'
    OptionsInput:
      type: object
      description: |-
        How to compute (the CLI's `--gravity-removal`, `--integrator`, `--seat-contact`, `--mass-scaling`,
        `--limits`); each absent field takes the CLI's default.
      properties:
        fit_model:
          type:
          - boolean
          - 'null'
          description: |-
            Fit the spine model's stiffness and damping to the measured head channel (`head_z`) and report the
            model's figures with the fitted model beside the default ones (default false).
        gravity_removal:
          oneOf:
          - $ref: '#/components/schemas/GravityRemoval'
            description: |-
              `mean` (default) removes each axis' whole-record mean before every evaluation; `none` leaves the
              signal as given.
          - type: 'null'
        integrator:
          oneOf:
          - $ref: '#/components/schemas/Integrator'
            description: 'The spine model''s integrator: `rk4` (default) or `exact`.'
          - type: 'null'
        limits:
          oneOf:
          - $ref: '#/components/schemas/Limits'
            description: 'Threshold profile of the daily exposure classes: `eu` (default) or `de`.'
          - type: 'null'
        mass_scaling:
          oneOf:
          - $ref: '#/components/schemas/MassScaling'
            description: 'How the spine model follows the body mass: `proportional` (default) or `masses-only`.'
          - type: 'null'
        seat_contact:
          oneOf:
          - $ref: '#/components/schemas/SeatContact'
            description: 'The buttock–seat contact: `linear` (default) or `compression-only`.'
          - type: 'null'
      additionalProperties: false
    Page_AssessmentSummary:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: |-
              An assessment in a list: what it is, whose, and its headline figures (the report with
              `?include=report`).
            required:
            - id
            - kind
            - status
            - recording_id
            - created_at
            properties:
              a8_ms2:
                type:
                - number
                - 'null'
                format: double
                description: A(8), the highest axis, m/s^2 (null until done, or without an ISO 2631-1 section).
              activity:
                type:
                - string
                - 'null'
                description: '`exposure.activity`, if the request named one.'
              baseline_assessment_id:
                oneOf:
                - $ref: '#/components/schemas/AssessmentId'
                  description: A scenario's baseline (null for a measured assessment).
                - type: 'null'
              created_at:
                $ref: '#/components/schemas/Timestamp'
              finished_at:
                oneOf:
                - $ref: '#/components/schemas/Timestamp'
                - type: 'null'
              id:
                $ref: '#/components/schemas/AssessmentId'
              kind:
                $ref: '#/components/schemas/AssessmentKind'
              measured_at:
                type:
                - string
                - 'null'
              operator_id:
                type:
                - string
                - 'null'
                description: The recording's labels.
              r:
                type:
                - number
                - 'null'
                format: double
                description: ISO 2631-5:2004 R at the end of the exposure years.
              recording_id:
                $ref: '#/components/schemas/RecordingId'
              report:
                oneOf:
                - $ref: '#/components/schemas/Report'
                  description: The report (with `?include=report`, once done).
                - type: 'null'
              s_ed_mpa:
                type:
                - number
                - 'null'
                format: double
                description: ISO 2631-5:2004 S_ed, MPa.
              status:
                $ref: '#/components/schemas/Status'
              superseded_by:
                oneOf:
                - $ref: '#/components/schemas/AssessmentId'
                - type: 'null'
              vdv_ms175:
                type:
                - number
                - 'null'
                format: double
                description: Daily VDV, the highest axis, m/s^1.75.
              vehicle_id:
                type:
                - string
                - 'null'
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_AuditEvent:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: One audit event.
            required:
            - id
            - at
            - action
            - target_id
            properties:
              action:
                $ref: '#/components/schemas/AuditAction'
              actor_key_id:
                oneOf:
                - $ref: '#/components/schemas/KeyId'
                  description: The API key that acted; absent for the command line (`spinedose keys`).
                - type: 'null'
              at:
                $ref: '#/components/schemas/Timestamp'
              id:
                $ref: '#/components/schemas/AuditId'
              target_id:
                type: string
                description: The id of the key, recording or operator acted on.
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_DeliveryView:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: 'One delivery: an event for this webhook, with every attempt''s outcome summed up.'
            required:
            - id
            - message_id
            - event_type
            - status
            - attempts
            - created_at
            properties:
              attempts:
                type: integer
                format: int64
                description: Requests made so far.
              created_at:
                $ref: '#/components/schemas/Timestamp'
                description: When the event happened.
              event_type:
                $ref: '#/components/schemas/EventType'
              finished_at:
                oneOf:
                - $ref: '#/components/schemas/Timestamp'
                  description: When it was delivered or given up.
                - type: 'null'
              id:
                $ref: '#/components/schemas/DeliveryId'
              last_attempt_at:
                oneOf:
                - $ref: '#/components/schemas/Timestamp'
                - type: 'null'
              last_error:
                type:
                - string
                - 'null'
                description: Why the last attempt did not deliver (none once delivered).
              last_status_code:
                type:
                - integer
                - 'null'
                format: int64
                description: The HTTP status of the last answer (none when the last attempt got no answer).
              message_id:
                type: string
                description: 'The `webhook-id` header of every attempt (`msg_…`): a receiver drops a repeat by it.'
              next_attempt_at:
                oneOf:
                - $ref: '#/components/schemas/Timestamp'
                  description: When the next attempt is due (pending deliveries only).
                - type: 'null'
              status:
                $ref: '#/components/schemas/DeliveryStatus'
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_OperatorView:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: An operator as the API shows it.
            required:
            - id
            - external_id
            - retirement_age
            - days_per_year
            - created_at
            - undated_recordings
            - profile_mismatches
            - warnings
            properties:
              birth_year:
                type:
                - integer
                - 'null'
                format: int32
              body_mass_kg:
                type:
                - number
                - 'null'
                format: double
              created_at:
                $ref: '#/components/schemas/Timestamp'
              days_per_year:
                type: integer
                format: int32
                minimum: 0
              display_name:
                type:
                - string
                - 'null'
              exposure_start_year:
                type:
                - integer
                - 'null'
                format: int32
              external_id:
                type: string
                description: The `operator_id` label of this operator's recordings.
              figures_problem:
                type:
                - string
                - 'null'
                description: Why the figures are missing when a stored day cannot be combined (e.g. more than 24 h).
              id:
                $ref: '#/components/schemas/OperatorId'
              last_30_days:
                oneOf:
                - $ref: '#/components/schemas/Last30Days'
                  description: The recorded days of the last 30 (today included, UTC); null when `figures_problem` says why.
                - type: 'null'
              profile_mismatches:
                type: array
                items:
                  $ref: '#/components/schemas/ProfileMismatch'
                description: |-
                  Current assessments whose subject the profile no longer gives (the profile changed since):
                  re-assessing the recording (`POST /api/v1/assessments {recording_id}`) makes them follow it.
              r_at_retirement:
                type:
                - number
                - 'null'
                format: double
                description: ISO 2631-5:2004 R through the retirement year (null without `birth_year` or a day with S_ed).
              r_risk:
                oneOf:
                - $ref: '#/components/schemas/Risk'
                  description: 'The 2004 class of `r_at_retirement`: low (< 0.8), moderate, high (> 1.2).'
                - type: 'null'
              retirement_age:
                type: integer
                format: int32
                minimum: 0
              sex:
                oneOf:
                - $ref: '#/components/schemas/Sex'
                - type: 'null'
              undated_recordings:
                type: array
                items:
                  $ref: '#/components/schemas/UndatedRecording'
                description: |-
                  Recordings whose `measured_at` names no day: they count in no day until dated
                  (`PATCH /api/v1/recordings/{id}`).
              warnings:
                type: array
                items:
                  $ref: '#/components/schemas/Warning'
                description: '`undated_recordings` while there are any, saying how to date them.'
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_RecordingSummary:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            allOf:
            - $ref: '#/components/schemas/Labels'
            - type: object
              required:
              - id
              - created_at
              - format
              - units
              - sample_rate_hz
              - samples
              - duration_s
              - detected_gravity_ms2
              - warnings
              - channels
              - source
              - status
              - segments
              properties:
                channels:
                  type: array
                  items:
                    type: string
                  description: |-
                    The channels held: the seat's `x`, `y`, `z`, then any floor and head channels (`floor_z`,
                    `head_x`, …) in the documented order.
                close_error:
                  type:
                  - string
                  - 'null'
                  description: Why the segments did not decode (status `failed`).
                content_sha256:
                  type:
                  - string
                  - 'null'
                  description: |-
                    SHA-256 (hex) of the uploaded file's bytes (the `file` part of a multipart upload), so whoever holds
                    the file can check that this recording is that file; `null` for recordings stored before it was kept.
                  pattern: ^[0-9a-f]{64}$
                created_at:
                  $ref: '#/components/schemas/Timestamp'
                detected_gravity_ms2:
                  $ref: '#/components/schemas/Xyz_f64'
                  description: 'Mean per axis in m/s² as decoded (≈ 9.81 on z for a DC-coupled sensor: the detected gravity).'
                duration_s:
                  type: number
                  format: double
                file_name:
                  type:
                  - string
                  - 'null'
                format:
                  $ref: '#/components/schemas/Format'
                id:
                  $ref: '#/components/schemas/RecordingId'
                sample_rate_hz:
                  type: number
                  format: double
                samples:
                  type: integer
                  format: int64
                  minimum: 0
                segments:
                  type: integer
                  format: int64
                  description: |-
                    Segments stored (an appendable recording; 0 for a file uploaded in one piece). While open, the
                    next segment's number; `samples`, `duration_s` and the means are then running figures.
                  minimum: 0
                source:
                  $ref: '#/components/schemas/SourceInfo'
                  description: What the decoder learnt about the source (time column, start time, columns, …).
                status:
                  $ref: '#/components/schemas/RecordingStatus'
                  description: |-
                    `open` while an appendable recording takes segments (not assessable yet), `complete` once stored
                    whole, `failed` when an idle close found its segments do not decode.
                units:
                  $ref: '#/components/schemas/Units'
                warnings:
                  type: array
                  items:
                    $ref: '#/components/schemas/Warning'
            description: What the service stored.
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Page_WebhookView:
      type: object
      description: Cursor pagination envelope.
      required:
      - items
      properties:
        items:
          type: array
          items:
            type: object
            description: A webhook as listed (its secret is shown only when it is created).
            required:
            - id
            - url
            - events
            - created_at
            properties:
              created_at:
                $ref: '#/components/schemas/Timestamp'
              events:
                type: array
                items:
                  $ref: '#/components/schemas/EventType'
              id:
                $ref: '#/components/schemas/WebhookId'
              url:
                type: string
        next_cursor:
          type:
          - string
          - 'null'
          description: Pass as `cursor` to get the next page; absent on the last page.
    Poles:
      type: object
      description: 'The poles of A: conjugate pairs (one entry per pair, by f_n) and real poles (s⁻¹, ascending |s|).'
      required:
      - complex
      - real_s
      properties:
        complex:
          type: array
          items:
            $ref: '#/components/schemas/ComplexPole'
        real_s:
          type: array
          items:
            type: number
            format: double
    Problem:
      type: object
      description: RFC 9457 problem details; `line`, `column` and `field` locate a bad upload or request field.
      required:
      - type
      - title
      - status
      - code
      - detail
      - instance
      properties:
        code:
          $ref: '#/components/schemas/ProblemCode'
        column:
          type:
          - integer
          - 'null'
          format: int64
          minimum: 0
        detail:
          type: string
        expected_seq:
          type:
          - integer
          - 'null'
          format: int32
          description: 'With `segment_out_of_order`: the segment number the recording takes next.'
          minimum: 0
        field:
          type:
          - string
          - 'null'
        instance:
          type: string
          description: The request path the problem occurred on.
        line:
          type:
          - integer
          - 'null'
          format: int64
          minimum: 0
        quota_bytes:
          type:
          - integer
          - 'null'
          format: int64
          description: 'With `tenant_quota_exceeded` and `tenant_storage_full`: the tenant''s stored-bytes quota.'
          minimum: 0
        segment:
          type:
          - integer
          - 'null'
          format: int32
          description: The segment of an appendable recording the problem is in (`line` is then the segment's own).
          minimum: 0
        status:
          type: integer
          format: int32
          minimum: 0
        title:
          type: string
        type:
          type: string
          description: A URI reference naming the broad kind of problem (`/problems/<kind>`); `code` is the precise reason.
        upload_bytes:
          type:
          - integer
          - 'null'
          format: int64
          description: |-
            With `tenant_quota_exceeded` and `tenant_storage_full`: the bytes this upload would store (0 when
            refused before its body was read).
          minimum: 0
        used_bytes:
          type:
          - integer
          - 'null'
          format: int64
          description: 'With `tenant_storage_full`: the bytes the tenant stores now.'
          minimum: 0
    ProblemCode:
      type: string
      description: The stable, machine-readable reason of a problem (`code`); clients match on it, people read `detail`.
      enum:
      - unauthorized
      - not_found
      - method_not_allowed
      - bad_request
      - invalid_query
      - unknown_parameter
      - malformed_body
      - invalid_body
      - invalid_input
      - payload_too_large
      - unsupported_media_type
      - unsupported_encoding
      - invalid_encoding
      - idempotency_key_reused
      - queue_full
      - invalid_label
      - malformed_request
      - uri_too_long
      - headers_too_large
      - request_timeout
      - too_many_uploads
      - server_busy
      - rate_limited
      - too_many_queued_jobs
      - tenant_quota_exceeded
      - tenant_storage_full
      - unknown_recording
      - unknown_assessment
      - unknown_series_signal
      - unknown_plot
      - unknown_operator
      - unknown_webhook
      - section_unavailable
      - recording_in_use
      - recording_busy
      - recording_open
      - recording_not_open
      - segment_conflict
      - segment_out_of_order
      - close_raced
      - assessment_not_done
      - assessment_busy
      - operator_exists
      - operator_has_recordings
      - day_exceeds_24h
      - invalid_operator
      - invalid_day_figures
      - webhook_target_forbidden
      - webhook_target_unresolvable
      - scenario_needs_floor
      - invalid_scenario
      - upload_interrupted
      - empty
      - truncated_row
      - non_numeric_cell
      - non_finite
      - bad_timestamp
      - duplicate_timestamp
      - non_monotonic_time
      - timestamp_gap
      - timestamp_jitter
      - sample_rate_required
      - sample_rate_mismatch
      - invalid_sample_rate
      - missing_columns
      - unknown_units
      - invalid_json
      - partial_sample
      - line_too_long
      - unknown_format
      - invalid_wav
      - invalid_scale
      - invalid_channels
      - units_conflict
      - invalid_stored_request
      - computation_panicked
      - attempts_exhausted
      - corrupt_samples
      - not_ready
      - insufficient_storage
      - internal
    ProfileMismatch:
      type: object
      description: A current assessment whose figures the operator's profile would now give otherwise.
      required:
      - assessment_id
      - recording_id
      - fields
      properties:
        assessment_id:
          $ref: '#/components/schemas/AssessmentId'
        fields:
          type: array
          items:
            type: string
          description: |-
            The subject and exposure fields (`body_mass_kg`, `age_years`, …) that were not requested and
            differ from what the profile gives now.
        recording_id:
          $ref: '#/components/schemas/RecordingId'
    Readiness:
      type: object
      description: '`/readyz`: each component the node needs.'
      required:
      - ready
      - database
      - blob_store
      properties:
        blob_store:
          $ref: '#/components/schemas/ComponentState'
        database:
          $ref: '#/components/schemas/ComponentState'
        ready:
          type: boolean
    RecordingId:
      type: string
      format: uuid
    RecordingPatch:
      type: object
      description: What a PATCH of a recording changes.
      required:
      - measured_at
      properties:
        measured_at:
          type: string
          format: date-time
          description: |-
            When it was measured, RFC 3339 (`2026-03-04T08:00:00Z`): its UTC date is the operator's day the
            recording belongs to.
          maxLength: 200
      additionalProperties: false
    RecordingStatus:
      type: string
      description: 'Where a recording is in its life: only a complete one can be assessed.'
      enum:
      - open
      - complete
      - failed
    RecordingSummary:
      allOf:
      - $ref: '#/components/schemas/Labels'
      - type: object
        required:
        - id
        - created_at
        - format
        - units
        - sample_rate_hz
        - samples
        - duration_s
        - detected_gravity_ms2
        - warnings
        - channels
        - source
        - status
        - segments
        properties:
          channels:
            type: array
            items:
              type: string
            description: |-
              The channels held: the seat's `x`, `y`, `z`, then any floor and head channels (`floor_z`,
              `head_x`, …) in the documented order.
          close_error:
            type:
            - string
            - 'null'
            description: Why the segments did not decode (status `failed`).
          content_sha256:
            type:
            - string
            - 'null'
            description: |-
              SHA-256 (hex) of the uploaded file's bytes (the `file` part of a multipart upload), so whoever holds
              the file can check that this recording is that file; `null` for recordings stored before it was kept.
            pattern: ^[0-9a-f]{64}$
          created_at:
            $ref: '#/components/schemas/Timestamp'
          detected_gravity_ms2:
            $ref: '#/components/schemas/Xyz_f64'
            description: 'Mean per axis in m/s² as decoded (≈ 9.81 on z for a DC-coupled sensor: the detected gravity).'
          duration_s:
            type: number
            format: double
          file_name:
            type:
            - string
            - 'null'
          format:
            $ref: '#/components/schemas/Format'
          id:
            $ref: '#/components/schemas/RecordingId'
          sample_rate_hz:
            type: number
            format: double
          samples:
            type: integer
            format: int64
            minimum: 0
          segments:
            type: integer
            format: int64
            description: |-
              Segments stored (an appendable recording; 0 for a file uploaded in one piece). While open, the
              next segment's number; `samples`, `duration_s` and the means are then running figures.
            minimum: 0
          source:
            $ref: '#/components/schemas/SourceInfo'
            description: What the decoder learnt about the source (time column, start time, columns, …).
          status:
            $ref: '#/components/schemas/RecordingStatus'
            description: |-
              `open` while an appendable recording takes segments (not assessable yet), `complete` once stored
              whole, `failed` when an idle close found its segments do not decode.
          units:
            $ref: '#/components/schemas/Units'
          warnings:
            type: array
            items:
              $ref: '#/components/schemas/Warning'
      description: What the service stored.
    Regime:
      type: string
      description: ISO 2631-5:2018 clause 4 regime. Serialises as `"severe"` / `"less_severe"`.
      enum:
      - severe
      - less_severe
    Report:
      type: object
      required:
      - software
      - input
      - exposure
      properties:
        comparison:
          oneOf:
          - $ref: '#/components/schemas/Comparison'
            description: A what-if assessment's figures beside its baseline's.
          - type: 'null'
        exposure:
          $ref: '#/components/schemas/ExposureSection'
        input:
          $ref: '#/components/schemas/InputSection'
        irf:
          oneOf:
          - $ref: '#/components/schemas/IrfReport'
          - type: 'null'
        iso2631_1:
          oneOf:
          - $ref: '#/components/schemas/Iso2631_1Report'
          - type: 'null'
        iso2631_5:
          oneOf:
          - $ref: '#/components/schemas/Iso2631_5Report'
            description: 'ISO 2631-5:2004 (edition "2004"): never mixed with the 2018 section.'
          - type: 'null'
        iso2631_5_2018:
          oneOf:
          - $ref: '#/components/schemas/Iso2631_5_2018Report'
            description: 'ISO 2631-5:2018 (edition "2018"): vertical axis, sex-specific risk and injury probability.'
          - type: 'null'
        model_fit:
          oneOf:
          - $ref: '#/components/schemas/ModelFitSection'
            description: The model fitted to the person (`options.fit_model` with a `head_z` channel).
          - type: 'null'
        seat_isolation:
          oneOf:
          - $ref: '#/components/schemas/SeatIsolationReport'
            description: 'ISO 10326-1 seat isolation: present when the recording has a `floor_z` channel.'
          - type: 'null'
        software:
          type: string
          description: The software that computed this report, `spinedose <version>`.
        spine:
          oneOf:
          - $ref: '#/components/schemas/SpineReport'
          - type: 'null'
        subject:
          oneOf:
          - $ref: '#/components/schemas/SubjectSection'
            description: Where each subject and exposure figure came from (absent in reports stored before it was kept).
          - type: 'null'
        validation:
          oneOf:
          - $ref: '#/components/schemas/ValidationSection'
            description: 'The model against the measured person: present when the recording has a `head_z` channel.'
          - type: 'null'
    Risk:
      type: string
      description: Probability class of an adverse health effect.
      enum:
      - low
      - moderate
      - high
    Risk2018:
      type: string
      description: |-
        The report's `r_risk`. Classified by the 2018 injury probability rather than by fixed R bounds: the 2018
        R means a different risk for each sex (P = 10 % at R = 0.72 male, 0.52 female), and the probability is
        the quantity Annex C actually gives. The 10 % and 50 % bounds are Annex C's own reference levels
        (Table C.2); phonometry uses the same bands (and splits a fourth above 90 %). The Annex C worked example
        (R = 1.22 male, P = 37 %) is moderate.
      enum:
      - low
      - moderate
      - high
    Scenario:
      oneOf:
      - type: object
        description: |-
          `{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio": 0.3}}}`: the seat
          signal the measured floor would give through this seat (needs `floor_z`).
        required:
        - seat
        properties:
          seat:
            $ref: '#/components/schemas/SeatScenario'
            description: |-
              `{"seat": {"suspension": {"natural_frequency_hz": 1.5, "damping_ratio": 0.3}}}`: the seat
              signal the measured floor would give through this seat (needs `floor_z`).
      - type: object
        description: '`{"daily_exposure_h": 4}`: the same signal over a shorter (or longer) day.'
        required:
        - daily_exposure_h
        properties:
          daily_exposure_h:
            type: number
            format: double
            description: '`{"daily_exposure_h": 4}`: the same signal over a shorter (or longer) day.'
      - type: object
        description: '`{"body_mass_kg": 95}`: the same signal for another operator.'
        required:
        - body_mass_kg
        properties:
          body_mass_kg:
            type: number
            format: double
            description: '`{"body_mass_kg": 95}`: the same signal for another operator.'
      description: |-
        One what-if scenario, as a client writes it: exactly one of the three. Read through [`ScenarioBody`], so
        a body naming two is refused by that rule, not as malformed JSON.
    SeatContact:
      type: string
      description: Buttock–seat contact law.
      enum:
      - linear
      - compression-only
    SeatIsolationReport:
      type: object
      description: The report's `seat_isolation` section.
      required:
      - seat_value_percent
      - seat_value_vdv_percent
      - transmissibility
      properties:
        resonance_hz:
          type:
          - number
          - 'null'
          format: double
          description: Frequency of the largest coherent (γ² ≥ 0.8) |H1| in 0.5–20 Hz, Hz; None if there is none.
        seat_value_percent:
          type: number
          format: double
          description: 'ISO 10326-1 SEAT: 100 · a_w,seat / a_w,floor (Wk), %.'
        seat_value_vdv_percent:
          type: number
          format: double
          description: 100 · VDV_seat / VDV_floor (Wk), %.
        transmissibility:
          type: array
          items:
            $ref: '#/components/schemas/TransmissibilityPoint'
          description: '|H1| floor → seat, 0.5–20 Hz.'
    SeatRoute:
      type: object
      description: The seat route (the paper's).
      required:
      - peak_acceleration_ms2
      - total_stress_mpa
      - percent
      - a30_ms2
      - curve
      properties:
        a30_ms2:
          type: number
          format: double
        curve:
          type: array
          items:
            $ref: '#/components/schemas/CurvePoint'
          description: 41 points from 0 to max(10 m/s², peak) (0.25 m/s² steps up to 10 m/s²).
        peak_acceleration_ms2:
          type: number
          format: double
        percent:
          type: number
          format: double
        total_stress_mpa:
          type: number
          format: double
          description: Eq. 2 at the peak, MPa.
    SeatScenario:
      type: object
      description: |-
        The seat a scenario puts between the floor and the operator: a vertical suspension, and optionally
        fore-aft (x) and lateral (y) ones; an axis without one passes the floor unchanged.
      required:
      - suspension
      properties:
        fore_aft:
          oneOf:
          - $ref: '#/components/schemas/Suspension'
            description: A fore-aft (x) suspension driven by `floor_x`; without it the seat's x is the floor's.
          - type: 'null'
        lateral:
          oneOf:
          - $ref: '#/components/schemas/Suspension'
            description: A lateral (y) suspension driven by `floor_y`; without it the seat's y is the floor's.
          - type: 'null'
        suspension:
          $ref: '#/components/schemas/Suspension'
          description: The vertical (z) suspension, driven by `floor_z`.
      additionalProperties: false
    SeriesPoints:
      type: object
      description: 'A decimated signal: times in seconds and values, of equal length.'
      required:
      - t_s
      - values
      properties:
        t_s:
          type: array
          items:
            type: number
            format: double
        values:
          type: array
          items:
            type: number
            format: float
    SeriesView:
      allOf:
      - $ref: '#/components/schemas/SeriesPoints'
      - type: object
        required:
        - signal
        - unit
        properties:
          signal:
            type: string
          unit:
            type: string
            description: 'Unit of `values`: m/s² for accelerations, N for forces.'
      description: A model time series, min/max decimated.
    Sex:
      type: string
      description: Reference subject of the ISO 2631-5:2018 Annex C risk model.
      enum:
      - male
      - female
    SignalWindow:
      type: object
      description: 'Two signals over the same short window: sample i is at `start_s + i · step_s`.'
      required:
      - start_s
      - step_s
      - measured_ms2
      - predicted_ms2
      properties:
        measured_ms2:
          type: array
          items:
            type: number
            format: float
        predicted_ms2:
          type: array
          items:
            type: number
            format: float
        start_s:
          type: number
          format: double
        step_s:
          type: number
          format: double
    Source:
      type: string
      description: Where one figure of the subject or exposure came from.
      enum:
      - request
      - operator
      - default
    SourceInfo:
      type: object
      description: Where the samples came from and what the parser decided.
      required:
      - format
      - units
      - rows
      - sample_rate_inferred
      - columns
      - warnings
      properties:
        columns:
          type: array
          items:
            type: string
          description: Source columns used for x, y, z (before axis mapping).
        extra_channels:
          type: array
          items:
            type: string
          description: |-
            Floor and head channels read besides the seat (`floor_z`, `head_x`, … on ISO axes, after the axis
            map), in the documented order; empty for a seat-only recording.
        format:
          $ref: '#/components/schemas/Format'
        rows:
          type: integer
          format: int64
          description: Data rows (samples) read from the file.
          minimum: 0
        sample_rate_inferred:
          type: boolean
          description: True when the rate came from the timestamps, false when it was declared.
        start_time:
          type:
          - string
          - 'null'
          description: ISO 8601 time of the first sample when the file had absolute times.
        time_column:
          oneOf:
          - $ref: '#/components/schemas/TimeKind'
          - type: 'null'
        units:
          $ref: '#/components/schemas/Units'
        warnings:
          type: array
          items:
            type: object
    SpineReport:
      type: object
      description: The report's `spine` section.
      required:
      - model
      - body_mass_kg
      - mass_scaling
      - integrator
      - contact
      - step_s
      - sub_steps_per_sample
      - natural_frequencies_hz
      - poles
      - seated_mass_kg
      - mass_above_l5s1_kg
      - seat_force_n
      - l5s1_force_n
      - bodies
      - seat_contact_lost_s
      - negative_seat_force
      properties:
        bodies:
          type: array
          items:
            $ref: '#/components/schemas/BodySummary'
          description: 'Bottom-up: pelvis, lower_torso, upper_torso, head_neck (absolute acceleration, dynamic part).'
        body_mass_kg:
          type: number
          format: double
        contact:
          $ref: '#/components/schemas/SeatContact'
        integrator:
          $ref: '#/components/schemas/Integrator'
          description: The integrator actually used (RK4 when contact is compression-only).
        l5s1_force_n:
          $ref: '#/components/schemas/ForceSummary'
        mass_above_l5s1_kg:
          type: number
          format: double
        mass_scaling:
          $ref: '#/components/schemas/MassScaling'
        model:
          type: string
          description: Parameter set name, e.g. "boileau-rakheja-1998".
        natural_frequencies_hz:
          type: array
          items:
            type: number
            format: double
          description: Undamped natural frequencies eig(K, M) of the scaled model, Hz.
        negative_seat_force:
          type: boolean
          description: Whether the linear seat element would pull at any sample (F_0 < 0).
        poles:
          $ref: '#/components/schemas/Poles'
        seat_contact_lost_s:
          type: number
          format: double
          description: Time the linear seat element spends in tension (linear contact) or off the seat (compression-only), s.
        seat_force_n:
          $ref: '#/components/schemas/ForceSummary'
        seated_mass_kg:
          type: number
          format: double
        step_s:
          type: number
          format: double
          description: 'Integration step h, s (RK4: the sub-step).'
        sub_steps_per_sample:
          type: integer
          format: int32
          minimum: 0
    Status:
      type: string
      description: Where an assessment's job is in its life.
      enum:
      - queued
      - running
      - done
      - failed
    SubjectInput:
      type: object
      description: The optional, unvalidated subject.
      properties:
        age_years:
          type:
          - number
          - 'null'
          format: double
          description: |-
            Years, above 0, at most 120 and not below `age_start_years` [default: age_start_years +
            exposure_years].
          maximum: 120
          exclusiveMinimum: 0
        body_mass_kg:
          type:
          - number
          - 'null'
          format: double
          description: '20–300 kg [default: 75].'
          maximum: 300
          minimum: 20
        sex:
          oneOf:
          - $ref: '#/components/schemas/Sex'
            description: '`male` (default) or `female`: ISO 2631-5:2018 Annex C''s reference subject.'
          - type: 'null'
      additionalProperties: false
    SubjectSection:
      type: object
      description: 'Where the figures of `exposure` came from: the request, the recording''s operator or the default.'
      required:
      - source
      properties:
        source:
          $ref: '#/components/schemas/SubjectSources'
    SubjectSources:
      type: object
      description: Where each subject and exposure figure of an assessment came from.
      required:
      - sex
      - body_mass_kg
      - age_years
      - age_start_years
      - exposure_years
      - days_per_year
      properties:
        age_start_years:
          $ref: '#/components/schemas/Source'
        age_years:
          $ref: '#/components/schemas/Source'
        body_mass_kg:
          $ref: '#/components/schemas/Source'
        days_per_year:
          $ref: '#/components/schemas/Source'
        exposure_years:
          $ref: '#/components/schemas/Source'
        sex:
          $ref: '#/components/schemas/Source'
      additionalProperties: false
    Suspension:
      type: object
      description: |-
        A validated linear suspension: f_n and ζ within [`NATURAL_FREQUENCY_RANGE_HZ`] and
        [`DAMPING_RATIO_RANGE`] once constructed (also when deserialised).
      required:
      - natural_frequency_hz
      - damping_ratio
      properties:
        damping_ratio:
          type: number
          format: double
          description: ζ = c / (2 √(k m)), 0.01 to 2 ([`DAMPING_RATIO_RANGE`]).
          maximum: 2
          minimum: 0.01
        natural_frequency_hz:
          type: number
          format: double
          description: f_n, Hz, 0.5 to 20 ([`NATURAL_FREQUENCY_RANGE_HZ`]).
          maximum: 20
          minimum: 0.5
    TimeKind:
      type: string
      description: How a file's time column is written.
      enum:
      - relative_seconds
      - relative_millis
      - epoch_seconds
      - epoch_millis
      - iso8601
    Timestamp:
      type: string
      format: date-time
    TransmissibilityPoint:
      type: object
      description: One point of a measured transmissibility curve.
      required:
      - f_hz
      - modulus
      - coherence
      properties:
        coherence:
          type: number
          format: double
          description: Ordinary coherence γ², 0–1.
        f_hz:
          type: number
          format: double
        modulus:
          type: number
          format: double
          description: '|H1|, output over input acceleration.'
    UndatedRecording:
      type: object
      description: A recording of the operator whose `measured_at` names no day.
      required:
      - recording_id
      - created_at
      properties:
        created_at:
          $ref: '#/components/schemas/Timestamp'
        file_name:
          type:
          - string
          - 'null'
        measured_at:
          type:
          - string
          - 'null'
          description: The label as sent, when it is not an RFC 3339 time.
        recording_id:
          $ref: '#/components/schemas/RecordingId'
    Units:
      type: string
      description: Units of the acceleration values in a file; everything downstream is m/s².
      enum:
      - m/s^2
      - g
      - mg
    UploadCoding:
      type: string
      description: The `Content-Encoding` values an upload may carry (matched case-blind); any other value is a 415.
      enum:
      - gzip
      - x-gzip
      - zstd
      - identity
    UploadForm:
      type: object
      description: 'A multipart upload: the file and, optionally, its labels.'
      required:
      - file
      properties:
        file:
          type: string
          format: binary
          description: The recording; its part's content type or file name tells the format, as for a raw body.
        metadata:
          $ref: '#/components/schemas/UploadMetadata'
          description: Labels as JSON; a label here overrides the same query parameter.
    UploadMetadata:
      type: object
      description: Labels sent as the multipart `metadata` part.
      properties:
        measured_at:
          type:
          - string
          - 'null'
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
        operator_id:
          type:
          - string
          - 'null'
          maxLength: 200
          minLength: 1
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
        vehicle_id:
          type:
          - string
          - 'null'
          maxLength: 200
          pattern: ^[^\u0000-\u001F\u007F-\u009F]*$
      additionalProperties: false
    ValidationSection:
      type: object
      description: 'The report''s `validation` section: the model''s predictions against what was measured on the person.'
      required:
      - head_z
      - head_z_window
      properties:
        head_z:
          $ref: '#/components/schemas/HeadValidationReport'
          description: The 4-body model's head/neck acceleration against the measured `head_z` (seed 000's plan).
        head_z_window:
          $ref: '#/components/schemas/SignalWindow'
          description: Both signals around the largest measured head shock, for the overlay plot.
    Warning:
      type: object
      description: |-
        A quality note that does not stop the assessment (the report's `input.warnings[]`).

        `code` is a stable snake_case identifier scripts can match on; `message` is for people.
      required:
      - code
      - message
      properties:
        code:
          type: string
        message:
          type: string
    WebhookId:
      type: string
      format: uuid
    WebhookView:
      type: object
      description: A webhook as listed (its secret is shown only when it is created).
      required:
      - id
      - url
      - events
      - created_at
      properties:
        created_at:
          $ref: '#/components/schemas/Timestamp'
        events:
          type: array
          items:
            $ref: '#/components/schemas/EventType'
        id:
          $ref: '#/components/schemas/WebhookId'
        url:
          type: string
    WhatIfInput:
      type: object
      description: 'What a what-if assessment varies: its baseline and the scenario.'
      required:
      - baseline_assessment_id
      - scenario
      properties:
        baseline_assessment_id:
          type: string
          description: The assessment whose recording and request the scenario starts from.
        scenario:
          $ref: '#/components/schemas/Scenario'
      additionalProperties: false
    WorkingLife:
      type: object
      description: R over the operator's working life, year by year.
      required:
      - birth_year
      - exposure_start_year
      - retirement_year
      - days_per_year
      - r_to_date
      - r_at_retirement
      - r_risk
      - years
      - assumptions
      properties:
        assumptions:
          type: array
          items:
            type: string
          description: Every default and extrapolation used, in words.
        birth_year:
          type: integer
          format: int32
        days_per_year:
          type: number
          format: double
          description: N.
        exposure_start_year:
          type: integer
          format: int32
        r_at_retirement:
          type: number
          format: double
          description: R through the retirement year.
        r_risk:
          $ref: '#/components/schemas/Risk'
          description: 'ISO 2631-5:2004 class of `r_at_retirement`: R < 0.8 low, > 1.2 high.'
        r_to_date:
          type: number
          format: double
          description: R through today's year (0 if exposure starts after it; R at retirement once it is past).
        retirement_year:
          type: integer
          format: int32
        years:
          type: array
          items:
            $ref: '#/components/schemas/WorkingYear'
          description: From the exposure start year through the retirement year.
    WorkingYear:
      type: object
      description: One calendar year of the working life.
      required:
      - year
      - age
      - basis
      - recorded_days
      - s_ed_mpa
      - dose_term_mpa
      - s_u_mpa
      - r_cumulative
      properties:
        age:
          type: integer
          format: int32
          description: 'Year − birth year, years: ISO 2631-5:2004''s b + i.'
        basis:
          $ref: '#/components/schemas/Basis'
        dose_term_mpa:
          type: number
          format: double
          description: The year's dose term S̄ N^(1/6), MPa.
        r_cumulative:
          type: number
          format: double
          description: 'R through this year: [Σ_{years so far} (S̄ N^(1/6) / (S_ui − c))⁶]^(1/6).'
        recorded_days:
          type: integer
          format: int32
          description: Recorded days in this calendar year (0 for assumed and projected years).
          minimum: 0
        s_ed_mpa:
          type: number
          format: double
          description: S̄ = (mean S_ed⁶ of the days it stands on)^(1/6), MPa.
        s_u_mpa:
          type: number
          format: double
          description: S_ui = 6.75 − 0.066 · age, MPa.
        year:
          type: integer
          format: int32
    Xyz_f64:
      type: object
      description: 'One value per axis; serialises as `{"x": .., "y": .., "z": ..}` as the report contract wants.'
      required:
      - x
      - y
      - z
      properties:
        x:
          type: number
          format: double
        y:
          type: number
          format: double
        z:
          type: number
          format: double
    YearR:
      type: object
      description: R accumulated up to one year of exposure.
      required:
      - year
      - age
      - s_u_mpa
      - r
      properties:
        age:
          type: number
          format: double
          description: b + i, years.
        r:
          type: number
          format: double
          description: R after years 1..=i.
        s_u_mpa:
          type: number
          format: double
          description: S_ui = 6.75 − 0.066 (b + i), MPa.
        year:
          type: integer
          format: int32
          description: 'i: year of exposure, 1..=n.'
          minimum: 0
    YearR2018:
      type: object
      description: R accumulated up to one year of exposure.
      required:
      - year
      - age
      - s_u_mpa
      - r
      - p_injury
      properties:
        age:
          type: number
          format: double
          description: The age at which this year's S_u,i is taken, years.
        p_injury:
          type: number
          format: double
          description: P(R) after years 1..=year, in [0, 1].
        r:
          type: number
          format: double
          description: R after years 1..=year.
        s_u_mpa:
          type: number
          format: double
          description: S_u,i = 6.75 − S_age · age, MPa.
        year:
          type: integer
          format: int32
          description: Year of exposure, 1..=n.
          minimum: 0
    ZonePosition:
      type: string
      description: Position of an exposure relative to the caution zone (bounds inclusive inside the zone).
      enum:
      - below
      - within
      - above
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: An API key from `spinedose keys create`
    metrics_token:
      type: http
      scheme: bearer
      description: The `--metrics-token` of the server, when it has one
tags:
- name: recordings
  description: Seat acceleration recordings
- name: assessments
  description: Assessments (durable jobs), reports, series and plots
- name: operators
  description: Operators, their days and working lives
- name: webhooks
  description: 'Webhooks: events POSTed to a URL, signed per the Standard Webhooks specification'
- name: audit
  description: The tenant's audit trail (ids, never labels)
- name: operations
  description: Health, readiness and metrics
