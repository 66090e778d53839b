# steerlabd as a Deployment behind a ClusterIP Service. DDS uses unicast peers through the
# headless Service (deploy/cyclonedds/kubernetes.xml, mounted from a ConfigMap).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: steerlabd
spec:
  replicas: 1
  selector:
    matchLabels: {app: steerlabd}
  template:
    metadata:
      labels: {app: steerlabd}
    spec:
      containers:
        - name: steerlabd
          image: steerlab:latest
          args: ["--listen", "0.0.0.0:8080", "--dds-config", "/etc/steerlab/dds/kubernetes.xml"]
          ports:
            - {containerPort: 8080, name: http}
          readinessProbe:
            httpGet: {path: /healthz, port: http}
          livenessProbe:
            httpGet: {path: /healthz, port: http}
          resources:
            requests: {cpu: "2", memory: 1Gi}
            limits: {cpu: "2", memory: 2Gi}
          volumeMounts:
            - {name: dds, mountPath: /etc/steerlab/dds}
      terminationGracePeriodSeconds: 40
      volumes:
        - name: dds
          configMap: {name: steerlab-dds}
---
apiVersion: v1
kind: Service
metadata:
  name: steerlabd
spec:
  selector: {app: steerlabd}
  ports:
    - {port: 8080, targetPort: http, name: http}
---
apiVersion: v1
kind: Service
metadata:
  name: steerlabd-peers
spec:
  clusterIP: None
  selector: {app: steerlabd}
  ports:
    - {port: 7400, protocol: UDP, name: dds}
